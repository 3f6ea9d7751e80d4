// The camera's time offset end to end (issue 12): a 5 ms step of the true offset on `mav` (the
// offset is observable there: the platform turns all the time), with the offsets' random walk of
// offset_run.h. Per keyframe (eq. 2's δt_ci, δt_cj), the newest keyframe's offset is within 1 ms
// of the new value 10 s after the step; one shared offset, which the marginalisation prior keeps
// near the old value, is still more than 2 ms off (the paper's case for the two offsets).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "offset_run.h"

namespace {

using namespace vilog::e2e;  // NOLINT: test-local helpers

// mav, the true offset 15 ms, 20 ms from 25 s on; the estimate starts at 0.
constexpr double kStepAtS = 25.0, kBeforeS = 0.015, kAfterS = 0.020;
const std::string kStepSets = "--set source.duration_s=40 --set 'source.faults.camera.dt_steps=[[25, 0.020]]'";

// The errors of a run's offsets against the truth: in the 10 s before the step (against the old
// value) and from 10 s after it (against the new one); every estimate finite.
struct StepErrors {
  bool finite = true;
  int before = 0, after = 0;
  double worst_before = 0.0, worst_after = 0.0, best_after = 1.0;
};
StepErrors stepErrors(const OffsetRun& run) {
  StepErrors e;
  for (const auto& [t, dt] : run.dt) {
    e.finite = e.finite && std::isfinite(dt);
    if (t >= kStepAtS - 10.0 && t < kStepAtS) {
      e.worst_before = std::max(e.worst_before, std::abs(dt - kBeforeS));
      ++e.before;
    }
    if (t >= kStepAtS + 10.0) {
      e.worst_after = std::max(e.worst_after, std::abs(dt - kAfterS));
      e.best_after = std::min(e.best_after, std::abs(dt - kAfterS));
      ++e.after;
    }
  }
  return e;
}

TEST(CameraTimeOffset, PerKeyframeOffsetsFollowAStepWithinTenSeconds) {
  const OffsetRun run = runOffset("vilog_offset_step_kf", "mav_vi.yaml", kStepSets);
  ASSERT_EQ(run.status, 0) << run.log;
  const StepErrors e = stepErrors(run);
  ASSERT_TRUE(e.finite);
  std::cout << "[ offset step ] per keyframe: worst error " << e.worst_before * 1e3 << " ms in the 10 s before, "
            << e.worst_after * 1e3 << " ms from 10 s after the step\n";
  ASSERT_GT(e.before, 20);
  ASSERT_GT(e.after, 10);
  EXPECT_LT(e.worst_before, 0.001);  // found from the guess 0 before the step
  EXPECT_LT(e.worst_after, 0.001);   // the figure
}

TEST(CameraTimeOffset, OneSharedOffsetDoesNotFollowTheStep) {
  const OffsetRun run = runOffset("vilog_offset_step_shared", "mav_vi.yaml",
                                  kStepSets + " --set sensors.cam0.dt_mode=shared");
  ASSERT_EQ(run.status, 0) << run.log;
  const StepErrors e = stepErrors(run);
  ASSERT_TRUE(e.finite);
  std::cout << "[ offset step ] shared: worst error " << e.worst_before * 1e3 << " ms in the 10 s before, smallest "
            << e.best_after * 1e3 << " ms from 10 s after the step\n";
  ASSERT_GT(e.before, 20);
  ASSERT_GT(e.after, 10);
  EXPECT_LT(e.worst_before, 0.001);  // it is estimated (not held at the guess 0) ...
  EXPECT_GT(e.best_after, 0.002);    // ... but cannot follow the step: the figure
}

}  // namespace
