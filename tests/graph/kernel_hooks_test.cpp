// The kernel hooks a sensor plugin relies on: requestNavState reusing or creating keyframes
// (between two existing ones too, initialised from the propagation service), and onMarginalize
// re-anchoring or marginalising the blocks a plugin owns at the leaving keyframe.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "graph_test_util.h"

namespace vilog::kernel::test {
namespace {

GraphOptions windowOf(int n) {
  GraphOptions options;
  options.window = n;
  options.keyframe.min_interval = 0;
  options.keyframe.max_interval = seconds(1.0);
  return options;
}

TEST(RequestNavState, CreatesReusesAndInsertsKeyframes) {
  GraphFixture f(windowOf(10));
  auto sensor = f.addSensor("gnss0", 'G');
  GraphManager& graph = *f.graph;

  const KeyframeId first = graph.requestNavState(seconds(1.0), seconds(0.02));
  ASSERT_EQ(first, 0);
  ASSERT_EQ(sensor->keyframes_seen.size(), 1u);
  EXPECT_EQ(sensor->keyframes_seen[0].stamp, seconds(1.0));
  // Its blocks, owned by the kernel, anchored there, initialised by the propagation.
  const BlockInfo* pose_info = f.states.info(state_names::navPose(0));
  ASSERT_NE(pose_info, nullptr);
  EXPECT_EQ(pose_info->owner, "kernel");
  EXPECT_EQ(pose_info->anchor, 0);
  const Pose expected = FakePropagation::poseAt(1.0);
  const Pose got = Pose::fromArray(f.states.find(state_names::navPose(0)));
  EXPECT_NEAR((got.p - expected.p).norm(), 0.0, 1e-12);
  EXPECT_NEAR(got.q.angularDistance(expected.q), 0.0, 1e-12);
  const double* sb = f.states.find(state_names::navSpeedBias(0));
  ASSERT_NE(sb, nullptr);
  EXPECT_DOUBLE_EQ(sb[0], 1.0);
  EXPECT_DOUBLE_EQ(sb[3], 0.01);
  EXPECT_DOUBLE_EQ(sb[8], 0.003);

  // Within the tolerance: reused, no new keyframe.
  EXPECT_EQ(graph.requestNavState(seconds(1.01), seconds(0.02)), 0);
  EXPECT_EQ(graph.requestNavState(seconds(0.99), seconds(0.02)), 0);
  EXPECT_EQ(graph.keyframes().size(), 1u);
  // Beyond it: a new one.
  EXPECT_EQ(graph.requestNavState(seconds(2.0), seconds(0.02)), 1);
  // Between two existing keyframes.
  EXPECT_EQ(graph.requestNavState(seconds(1.5), seconds(0.02)), 2);
  const std::vector<KeyframeInfo> kfs = graph.keyframes();
  ASSERT_EQ(kfs.size(), 3u);
  EXPECT_EQ(kfs[0].id, 0);
  EXPECT_EQ(kfs[1].id, 2);
  EXPECT_EQ(kfs[2].id, 1);
  EXPECT_EQ(kfs[1].stamp, seconds(1.5));
  ASSERT_EQ(sensor->keyframes_seen.size(), 3u);
  EXPECT_EQ(sensor->keyframes_seen[2].id, 2);
  const Pose mid = Pose::fromArray(f.states.find(state_names::navPose(2)));
  EXPECT_NEAR((mid.p - FakePropagation::poseAt(1.5).p).norm(), 0.0, 1e-12);
  // The nearest of two candidates within the tolerance.
  EXPECT_EQ(graph.requestNavState(seconds(1.8), seconds(0.4)), 1);
  EXPECT_EQ(graph.requestNavState(seconds(1.7), seconds(0.4)), 2);
  // Before the window: nothing.
  EXPECT_EQ(graph.requestNavState(seconds(0.5), seconds(0.02)), kNoKeyframe);
  EXPECT_EQ(graph.keyframes().size(), 3u);
  EXPECT_TRUE(graph.keyframe(2).has_value());
  EXPECT_FALSE(graph.keyframe(7).has_value());
}

TEST(RequestNavState, NoKeyframeWithoutPropagation) {
  // Outside the propagated span.
  GraphFixture f(windowOf(10), nullptr, seconds(3.0));
  EXPECT_EQ(f.graph->requestNavState(seconds(5.0), 0), kNoKeyframe);
  EXPECT_EQ(f.graph->requestNavState(seconds(2.0), 0), 0);
  // No service at all.
  StateRegistryImpl states;
  ServiceRegistryImpl services;
  GraphManager graph(states, services, windowOf(10), nullptr);
  EXPECT_EQ(graph.requestNavState(seconds(1.0), seconds(1.0)), kNoKeyframe);
  EXPECT_EQ(graph.scheduleKeyframe(seconds(1.0)), kNoKeyframe);
  EXPECT_TRUE(graph.keyframes().empty());
}

TEST(ScheduleKeyframe, TimeAndMotionThresholds) {
  GraphOptions options = windowOf(50);
  options.keyframe.min_interval = seconds(0.1);
  options.keyframe.max_interval = seconds(2.0);
  options.keyframe.min_translation_m = 0.5;  // the fake moves 1.12 m/s
  options.keyframe.min_rotation_rad = 10.0;  // never
  GraphFixture f(options);
  GraphManager& graph = *f.graph;
  EXPECT_EQ(graph.scheduleKeyframe(seconds(0.0)), 0);
  EXPECT_EQ(graph.scheduleKeyframe(seconds(0.05)), kNoKeyframe);  // < min_interval
  EXPECT_EQ(graph.scheduleKeyframe(seconds(0.3)), kNoKeyframe);   // 0.34 m
  EXPECT_EQ(graph.scheduleKeyframe(seconds(0.5)), 1);             // 0.56 m
  options.keyframe.min_translation_m = 100.0;
  GraphFixture g(options);
  EXPECT_EQ(g.graph->scheduleKeyframe(seconds(0.0)), 0);
  EXPECT_EQ(g.graph->scheduleKeyframe(seconds(1.9)), kNoKeyframe);
  EXPECT_EQ(g.graph->scheduleKeyframe(seconds(2.0)), 1);  // max_interval
}

TEST(ReadyToSolve, WaitsForEverySensor) {
  GraphFixture f(windowOf(10));
  auto slow = f.addSensor("lidar0", 'L');
  f.graph->scheduleKeyframe(seconds(1.0));
  slow->ready_until = seconds(0.9);
  EXPECT_FALSE(f.graph->readyToSolve(seconds(1.2)));
  slow->ready_until = seconds(1.0);
  EXPECT_FALSE(f.graph->readyToSolve(seconds(0.95)));  // stream time before the keyframe
  EXPECT_TRUE(f.graph->readyToSolve(seconds(1.2)));
  f.graph->solveWindow();
  EXPECT_FALSE(f.graph->readyToSolve(seconds(1.2)));  // nothing new
}

std::string own(KeyframeId kf) { return "test/" + std::to_string(kf) + "/x"; }

// A camera-like sensor: one R^1 block per keyframe (absolute factor), two "features" anchored
// at keyframe 0 seen from every keyframe. When keyframe 0 leaves, feature 0 is re-anchored (its
// factor on keyframe 0 retired and re-expressed) and feature 1 marginalised with the keyframe.
TEST(OnMarginalize, ReanchorsOrMarginalizesOwnedBlocks) {
  GraphFixture f(windowOf(2));
  auto cam = f.addSensor("cam0", 'V');
  GraphManager& graph = *f.graph;
  std::map<std::pair<std::string, KeyframeId>, FactorId> feature_factor;
  KeyframeId emitted = kNoKeyframe;
  FactorId replacement = 0;
  cam->on_keyframe = [&](const KeyframeInfo& k) {
    const double v = 0.1 * k.id;
    f.states.create(own(k.id), ManifoldKind::kEuclidean, 1, &v, "cam0", k.id);
    if (k.id == 0) {
      const double d0 = 1.0, d1 = 2.0;
      f.states.create("feat/cam0/0", ManifoldKind::kEuclidean, 1, &d0, "cam0", 0);
      f.states.create("feat/cam0/1", ManifoldKind::kEuclidean, 1, &d1, "cam0", 0);
    }
  };
  cam->on_emit = [&](WindowBatch& batch) {
    for (const KeyframeInfo& k : graph.keyframes()) {
      if (k.id <= emitted) continue;
      batch.add(std::make_shared<AbsoluteFactor>('V', k.id, own(k.id),
                                                 Eigen::VectorXd::Constant(1, 0.1 * k.id), 0.1));
      for (const std::string feat : {"feat/cam0/0", "feat/cam0/1"}) {
        if (!f.states.contains(feat)) continue;
        const double z = (feat == "feat/cam0/0" ? 1.0 : 2.0) - 0.1 * k.id;
        feature_factor[{feat, k.id}] = batch.add(std::make_shared<OffsetFactor>(
            'V', k.id, own(k.id), feat, Eigen::VectorXd::Constant(1, z), 0.2));
      }
      emitted = k.id;
    }
  };
  cam->on_marginalize = [&](MarginalizationBatch& batch) {
    const KeyframeId leaving = batch.leaving();
    batch.marginalize(own(leaving));
    if (leaving != 0) return;
    const KeyframeId next = graph.keyframes()[1].id;
    batch.reanchor("feat/cam0/0", next);
    batch.changes().retire(feature_factor.at({"feat/cam0/0", 0}));
    replacement = batch.changes().add(std::make_shared<AbsoluteFactor>(
        'V', next, "feat/cam0/0", Eigen::VectorXd::Constant(1, 1.0), 0.2));
    batch.marginalize("feat/cam0/1");
  };

  for (int k = 0; k < 3; ++k) {
    graph.scheduleKeyframe(seconds(k));
    graph.solveWindow();
  }
  // Keyframe 0 left in the third window.
  ASSERT_EQ(cam->marginalized, std::vector<KeyframeId>{0});
  ASSERT_EQ(graph.keyframes().front().id, 1);
  // Re-anchored: alive, active, anchored at keyframe 1; its old factor retired, the new active.
  const BlockInfo* feat0 = f.states.info("feat/cam0/0");
  ASSERT_NE(feat0, nullptr);
  EXPECT_EQ(feat0->anchor, 1);
  EXPECT_EQ(feat0->status, BlockStatus::kActive);
  EXPECT_FALSE(graph.isActive(feature_factor.at({"feat/cam0/0", 0})));
  EXPECT_TRUE(graph.isActive(replacement));
  EXPECT_TRUE(graph.isActive(feature_factor.at({"feat/cam0/0", 1})));
  // Marginalised: gone, with the keyframe's own blocks and every factor on them.
  EXPECT_EQ(f.states.find("feat/cam0/1"), nullptr);
  EXPECT_EQ(f.states.find(own(0)), nullptr);
  EXPECT_EQ(f.states.find(state_names::navPose(0)), nullptr);
  EXPECT_FALSE(graph.isActive(feature_factor.at({"feat/cam0/1", 1})));
  // The prior connects what feature 1 tied together (keyframes 1 and 2), not the re-anchored
  // feature: its factor on the leaving keyframe was retired before the Schur complement.
  ASSERT_NE(graph.prior(), nullptr);
  std::vector<std::string> prior_blocks;
  for (const auto& b : graph.prior()->priorBlocks()) prior_blocks.push_back(b.name);
  EXPECT_NE(std::find(prior_blocks.begin(), prior_blocks.end(), own(1)), prior_blocks.end());
  EXPECT_NE(std::find(prior_blocks.begin(), prior_blocks.end(), own(2)), prior_blocks.end());
  EXPECT_EQ(std::find(prior_blocks.begin(), prior_blocks.end(), "feat/cam0/0"),
            prior_blocks.end());
}

TEST(OnMarginalize, UnnamedAnchoredBlocksLeaveWithTheirKeyframe) {
  GraphFixture f(windowOf(1));
  auto s = f.addSensor("x0", 'X');
  s->on_keyframe = [&](const KeyframeInfo& k) {
    const double v = 0.0;
    f.states.create(own(k.id), ManifoldKind::kEuclidean, 1, &v, "x0", k.id);
  };
  KeyframeId emitted = kNoKeyframe;
  s->on_emit = [&](WindowBatch& batch) {
    for (const KeyframeInfo& k : f.graph->keyframes()) {
      if (k.id <= emitted) continue;
      batch.add(std::make_shared<AbsoluteFactor>('X', k.id, own(k.id),
                                                 Eigen::VectorXd::Constant(1, 1.0), 1.0));
      emitted = k.id;
    }
  };
  for (int k = 0; k < 2; ++k) {
    f.graph->scheduleKeyframe(seconds(k));
    f.graph->solveWindow();
  }
  EXPECT_EQ(f.states.find(own(0)), nullptr);
  EXPECT_NE(f.states.find(own(1)), nullptr);
}

}  // namespace
}  // namespace vilog::kernel::test
