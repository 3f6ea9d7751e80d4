// The > 50 % frame rule through the production graph manager with the chi2 policy: the kernel
// keeps each frame's N^all and removals across windows (the policy stays stateless), a frame is
// one sensor's factors on one keyframe (two cameras, two frames), and a degraded frame stays
// degraded (its later factors are refused).
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../graph/graph_test_util.h"
#include "policy_chi2/chi2_policy.h"
#include "policy_test_util.h"

namespace vilog::kernel::test {
namespace {

// e = (x − z − shift) / σ on a 1-D block; `shift` is the test's, so that a factor that was
// consistent in one window turns into an outlier in the next.
class ShiftableFactor final : public Factor {
 public:
  ShiftableFactor(KeyframeId kf, std::string block, std::shared_ptr<double> shift)
      : Factor(modality::kVisual, kf, 1, {std::move(block)}), shift_(std::move(shift)) {}
  bool evaluate(const double* const* p, double* r, double** J) const override {
    r[0] = (p[0][0] - *shift_) / kSigma;
    if (J != nullptr && J[0] != nullptr) J[0][0] = 1.0 / kSigma;
    return true;
  }
  static constexpr double kSigma = 0.1;

 private:
  std::shared_ptr<double> shift_;
};

constexpr double kOutlier = 5.0;  // 50 σ: D = 2500, far above χ²(0.99, 1) = 6.63

struct Camera {
  std::shared_ptr<HookSensor> sensor;
  std::vector<std::shared_ptr<double>> shifts;
  std::vector<FactorId> ids;
  std::vector<std::pair<KeyframeId, int>> pending;  // (keyframe, count) to emit next window
};

class Chi2InGraph : public ::testing::Test {
 protected:
  Chi2InGraph()
      : policy_(std::make_shared<policies::ChiSquarePolicy>(
            policies::testing::configuredPolicy<policies::ChiSquarePolicy>("{}"))),
        fixture_(options(), policy_) {
    for (const char* name : {"cam0", "cam1"}) {
      Camera& camera = cameras_[name];
      camera.sensor = fixture_.addSensor(name, modality::kVisual);
      camera.sensor->on_emit = [this, name](WindowBatch& batch) { emitOf(name, batch); };
    }
  }
  static GraphOptions options() {
    GraphOptions o;
    o.window = 10;
    o.keyframe.min_interval = 0;
    o.keyframe.max_interval = seconds(1.0);
    return o;
  }
  // Each factor on its own block, held near 0 by a tight prior of the sensor's (not judged).
  void emitOf(const std::string& name, WindowBatch& batch) {
    Camera& camera = cameras_[name];
    for (const auto& [kf, count] : camera.pending) {
      for (int i = 0; i < count; ++i) {
        const std::string block = "test/" + name + "/" + std::to_string(camera.ids.size());
        const double zero = 0.0;
        fixture_.states.create(block, ManifoldKind::kEuclidean, 1, &zero, name, kf);
        batch.add(std::make_shared<AbsoluteFactor>(modality::kPrior, kf, block,
                                                   Eigen::VectorXd::Zero(1), 1e-4));
        camera.shifts.push_back(std::make_shared<double>(0.0));
        camera.ids.push_back(
            batch.add(std::make_shared<ShiftableFactor>(kf, block, camera.shifts.back())));
      }
    }
    camera.pending.clear();
  }
  WindowResult step(int k) {
    fixture_.graph->scheduleKeyframe(seconds(k));
    return fixture_.graph->solveWindow();
  }

  std::shared_ptr<policies::ChiSquarePolicy> policy_;
  GraphFixture fixture_;
  std::map<std::string, Camera> cameras_;
};

TEST_F(Chi2InGraph, FortyPercentThenAThirdOfTheRestDegradesTheFrame) {
  Camera& cam0 = cameras_["cam0"];
  Camera& cam1 = cameras_["cam1"];
  fixture_.graph->scheduleKeyframe(seconds(0));
  const KeyframeId kf = fixture_.graph->keyframes().front().id;
  cam0.pending = {{kf, 10}};
  cam1.pending = {{kf, 4}};
  // Window 0: every factor consistent, nothing culled.
  const WindowResult w_clean = fixture_.graph->solveWindow();
  EXPECT_EQ(w_clean.record.factors_after.at(modality::kVisual), 14);
  // Window 1: 4 of cam0's 10 factors turn into outliers (40 %): those 4 go, the frame stays.
  for (int i = 0; i < 4; ++i) *cam0.shifts[i] = kOutlier;
  const WindowResult w0 = step(1);
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(fixture_.graph->isActive(cam0.ids[i])) << i;
  for (int i = 4; i < 10; ++i) EXPECT_TRUE(fixture_.graph->isActive(cam0.ids[i])) << i;
  EXPECT_TRUE(w0.record.degraded.empty());
  EXPECT_FALSE(fixture_.graph->isDegraded("cam0", kf));

  // Window 2: 2 of the 6 survivors turn into outliers: 6 of N^all = 10 removed (60 %).
  *cam0.shifts[4] = kOutlier;
  *cam0.shifts[5] = kOutlier;
  const WindowResult w1 = step(2);
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(fixture_.graph->isActive(cam0.ids[i])) << i;
  ASSERT_EQ(w1.record.degraded.size(), 1u);
  EXPECT_EQ(w1.record.degraded[0], (DegradedPair{modality::kVisual, kf, "cam0"}));
  EXPECT_TRUE(fixture_.graph->isDegraded("cam0", kf));
  // cam1 is another frame of the same letter on that keyframe: untouched.
  EXPECT_FALSE(fixture_.graph->isDegraded("cam1", kf));
  for (FactorId id : cam1.ids) EXPECT_TRUE(fixture_.graph->isActive(id));

  // Window 3: a degraded frame stays degraded: cam0's new factor on that keyframe is refused,
  // cam1's is taken; and the frame is not reported again.
  cam0.pending = {{kf, 1}};
  cam1.pending = {{kf, 1}};
  const WindowResult w2 = step(3);
  EXPECT_FALSE(fixture_.graph->isActive(cam0.ids.back()));
  EXPECT_TRUE(fixture_.graph->isActive(cam1.ids.back()));
  EXPECT_TRUE(w2.record.degraded.empty());
}

}  // namespace
}  // namespace vilog::kernel::test
