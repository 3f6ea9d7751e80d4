// The camera's time offset end to end (issue 12): a 5 ms step of the true offset on `mav` (the
// offset is observable there: the platform turns all the time), with the offsets' random walk of
// offset_run.h. Per keyframe (eq. 2's δt_ci, δt_cj), the newest keyframe's offset is within 1 ms
// of the new value 10 s after the step; one shared offset, which the marginalisation prior keeps
// near the old value, is still more than 2 ms off (the paper's case for the two offsets).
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

TEST(CameraTimeOffset, PerKeyframeOffsetsFollowAStepWithinTenSeconds) {
  const OffsetRun run = runOffset("vilog_offset_step_kf", "mav_vi.yaml", kStepSets);
  ASSERT_EQ(run.status, 0) << run.log;
  int before = 0, after = 0;
  double worst_before = 0.0, worst_after = 0.0;
  for (const auto& [t, dt] : run.dt) {
    ASSERT_TRUE(std::isfinite(dt)) << "at " << t << " s";
    if (t >= kStepAtS - 10.0 && t < kStepAtS) {
      worst_before = std::max(worst_before, std::abs(dt - kBeforeS));
      ++before;
    }
    if (t >= kStepAtS + 10.0) {
      worst_after = std::max(worst_after, std::abs(dt - kAfterS));
      ++after;
    }
  }
  std::cout << "[ offset step ] per keyframe: worst error " << worst_before * 1e3 << " ms in the 10 s before, "
            << worst_after * 1e3 << " ms from 10 s after the step\n";
  ASSERT_GT(before, 20);
  ASSERT_GT(after, 10);
  EXPECT_LT(worst_before, 0.001);  // found from the guess 0 before the step
  EXPECT_LT(worst_after, 0.001);   // the figure
}

TEST(CameraTimeOffset, OneSharedOffsetDoesNotFollowTheStep) {
  const OffsetRun run = runOffset("vilog_offset_step_shared", "mav_vi.yaml",
                                  kStepSets + " --set sensors.cam0.dt_mode=shared");
  ASSERT_EQ(run.status, 0) << run.log;
  int before = 0, after = 0;
  double worst_before = 0.0, best_after = 1.0;
  for (const auto& [t, dt] : run.dt) {
    ASSERT_TRUE(std::isfinite(dt)) << "at " << t << " s";
    if (t >= kStepAtS - 10.0 && t < kStepAtS) {
      worst_before = std::max(worst_before, std::abs(dt - kBeforeS));
      ++before;
    }
    if (t >= kStepAtS + 10.0) {
      best_after = std::min(best_after, std::abs(dt - kAfterS));
      ++after;
    }
  }
  std::cout << "[ offset step ] shared: worst error " << worst_before * 1e3 << " ms in the 10 s before, smallest "
            << best_after * 1e3 << " ms from 10 s after the step\n";
  ASSERT_GT(before, 20);
  ASSERT_GT(after, 10);
  EXPECT_LT(worst_before, 0.001);  // it is estimated (not held at the guess 0) ...
  EXPECT_GT(best_after, 0.002);    // ... but cannot follow the step: the figure
}

}  // namespace
