// GraphAccess::flagDegenerate: a sensor says that its frame on a keyframe constrains the pose
// poorly (a LiDAR in a corridor). The kernel records it in the window's record (topology.csv's
// `degenerate`), once per frame, apart from the policy's culling: nothing is removed.
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "graph_test_util.h"

namespace vilog::kernel::test {
namespace {

GraphOptions options() {
  GraphOptions o;
  o.window = 3;
  o.keyframe.min_interval = 0;
  o.keyframe.max_interval = seconds(1.0);
  return o;
}

class DegenerateFlag : public ::testing::Test {
 protected:
  DegenerateFlag() : fixture_(options()) {
    lidar_ = fixture_.addSensor("lidar0", modality::kLidar);
    lidar_->on_emit = [this](WindowBatch& batch) {
      const std::vector<KeyframeInfo> keyframes = fixture_.graph->keyframes();
      const KeyframeInfo newest = keyframes.back();
      const std::string block = "test/lidar0/" + std::to_string(newest.id);
      const double zero = 0.0;
      fixture_.states.create(block, ManifoldKind::kEuclidean, 1, &zero, "lidar0", newest.id);
      ids_.push_back(batch.add(std::make_shared<AbsoluteFactor>(
          modality::kLidar, newest.id, block, Eigen::VectorXd::Zero(1), 0.1)));
      for (KeyframeId kf : flag_) fixture_.graph->flagDegenerate("lidar0", kf, 1e-4);
      flag_.clear();
    };
  }
  WindowResult step(int k) {
    fixture_.graph->scheduleKeyframe(seconds(k));
    return fixture_.graph->solveWindow();
  }

  GraphFixture fixture_;
  std::shared_ptr<HookSensor> lidar_;
  std::vector<KeyframeId> flag_;
  std::vector<FactorId> ids_;
};

TEST_F(DegenerateFlag, AFlaggedFrameIsRecordedOnceAndKeepsItsFactors) {
  const WindowResult w0 = step(0);
  EXPECT_TRUE(w0.record.degenerate.empty());
  const KeyframeId kf0 = fixture_.graph->keyframes().front().id;

  step(1);
  const KeyframeId kf1 = fixture_.graph->keyframes().back().id;
  flag_ = {kf1, kf0};
  const WindowResult w2 = step(2);
  ASSERT_EQ(w2.record.degenerate.size(), 2u);
  // In (modality, keyframe, sensor) order, with the sensor's letter.
  EXPECT_EQ(w2.record.degenerate[0], (DegradedPair{modality::kLidar, kf0, "lidar0"}));
  EXPECT_EQ(w2.record.degenerate[1], (DegradedPair{modality::kLidar, kf1, "lidar0"}));
  // Not an inconsistency: nothing culled, no frame degraded, every factor still active.
  EXPECT_TRUE(w2.record.degraded.empty());
  EXPECT_EQ(w2.record.factors_before.at(modality::kLidar),
            w2.record.factors_after.at(modality::kLidar));
  for (FactorId id : ids_) EXPECT_TRUE(fixture_.graph->isActive(id));
  EXPECT_FALSE(fixture_.graph->isDegraded("lidar0", kf1));

  // Flagged again: not recorded twice. A keyframe that left the window: ignored.
  flag_ = {kf1};
  const WindowResult w3 = step(3);
  EXPECT_TRUE(w3.record.degenerate.empty());
  flag_ = {kf0};  // kf0 left with the window of 3 keyframes
  ASSERT_FALSE(fixture_.graph->keyframe(kf0).has_value());
  const WindowResult w4 = step(4);
  EXPECT_TRUE(w4.record.degenerate.empty());
}

TEST_F(DegenerateFlag, AnUnknownSensorIsIgnored) {
  step(0);
  const KeyframeId kf = fixture_.graph->keyframes().front().id;
  lidar_->on_emit = [this, kf](WindowBatch&) { fixture_.graph->flagDegenerate("nobody", kf, 0.0); };
  const WindowResult w = step(1);
  EXPECT_TRUE(w.record.degenerate.empty());
}

}  // namespace
}  // namespace vilog::kernel::test
