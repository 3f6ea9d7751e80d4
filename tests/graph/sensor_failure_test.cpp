// A sensor that throws while running is marked failed for that window (WindowRecord.failed,
// absent from the topology, its half-emitted factors rolled back); the others go on, and it
// takes part again in the next window.
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "graph_test_util.h"

namespace vilog::kernel::test {
namespace {

std::string own(KeyframeId kf) { return "test/" + std::to_string(kf) + "/x"; }

TEST(SensorFailure, ThrowingEmitFailsItsModalityForThatWindowOnly) {
  GraphOptions options;
  options.window = 5;
  options.keyframe.min_interval = 0;
  options.keyframe.max_interval = seconds(1.0);
  GraphFixture f(options);
  auto gnss = f.addSensor("gnss0", modality::kGnss);
  auto cam = f.addSensor("cam0", modality::kVisual);
  gnss->on_keyframe = [&](const KeyframeInfo& k) {
    const double v = 0.0;
    f.states.create(own(k.id), ManifoldKind::kEuclidean, 1, &v, "gnss0", k.id);
  };
  auto absolute = [&](Modality m, KeyframeId kf) {
    return std::make_shared<AbsoluteFactor>(m, kf, own(kf), Eigen::VectorXd::Constant(1, 1.0), 1.0);
  };
  gnss->on_emit = [&](WindowBatch& batch) {
    batch.add(absolute(modality::kGnss, f.graph->keyframes().back().id));
  };
  FactorId half_emitted = 0;
  cam->on_emit = [&](WindowBatch& batch) {
    const KeyframeId kf = f.graph->keyframes().back().id;
    const FactorId id = batch.add(absolute(modality::kVisual, kf));
    if (kf == 2) {
      half_emitted = id;
      throw std::runtime_error("tracker lost its mind");
    }
  };
  std::vector<WindowRecord> records;
  for (int k = 0; k < 4; ++k) {
    f.graph->scheduleKeyframe(seconds(k));
    records.push_back(f.graph->solveWindow().record);
  }
  EXPECT_EQ(records[1].topology, "VG");
  EXPECT_TRUE(records[1].failed.empty());
  EXPECT_EQ(records[2].topology, "G");
  ASSERT_EQ(records[2].failed.size(), 1u);
  EXPECT_EQ(records[2].failed[0], modality::kVisual);
  EXPECT_NE(half_emitted, 0u);
  EXPECT_FALSE(f.graph->isActive(half_emitted));
  EXPECT_EQ(records[2].factors_before.at(modality::kVisual), 2);  // keyframes 0, 1
  EXPECT_EQ(records[2].factors_before.at(modality::kGnss), 3);
  EXPECT_EQ(records[3].topology, "VG");
  EXPECT_TRUE(records[3].failed.empty());
  EXPECT_EQ(cam->emits, 4);
}

TEST(SensorFailure, MarkFailedBeforeTheWindowSkipsItsEmit) {
  GraphOptions options;
  options.keyframe.max_interval = seconds(1.0);
  GraphFixture f(options);
  auto cam = f.addSensor("cam0", modality::kVisual);
  f.graph->scheduleKeyframe(seconds(0));
  f.graph->markFailed("cam0", "consume() threw");
  const WindowRecord r = f.graph->solveWindow().record;
  EXPECT_EQ(cam->emits, 0);
  EXPECT_EQ(r.failed, std::vector<Modality>{modality::kVisual});
  f.graph->scheduleKeyframe(seconds(1));
  EXPECT_TRUE(f.graph->solveWindow().record.failed.empty());
  EXPECT_EQ(cam->emits, 1);
}

}  // namespace
}  // namespace vilog::kernel::test
