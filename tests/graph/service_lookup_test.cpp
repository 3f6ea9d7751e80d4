// Services are looked up when first needed, not at initialisation (DESIGN.md, services): sensors
// initialise in config order, so a camera listed before the LiDAR finds no depth provider in its
// initialize() but finds it at its first emit(); a missing service is not an error (nullptr).
#include <memory>
#include <optional>

#include <gtest/gtest.h>

#include "graph_test_util.h"
#include "vilog/services/depth_provider.h"

namespace vilog::kernel::test {
namespace {

// A depth provider that answers every ray with a plane 4 m ahead.
class PlaneAhead final : public DepthProvider {
 public:
  std::optional<DepthEstimate> depthAlongRay(KeyframeId keyframe, const Eigen::Vector3d& origin_k,
                                             const Eigen::Vector3d& direction_k,
                                             double max_range_m) const override {
    if (keyframe == kNoKeyframe || direction_k.z() <= 0.0) return std::nullopt;
    const double depth = (4.0 - origin_k.z()) / direction_k.z();
    if (depth > max_range_m) return std::nullopt;
    DepthEstimate e;
    e.depth_m = depth;
    e.sigma_m = 0.02;
    e.normal_k = -Eigen::Vector3d::UnitZ();
    e.support = 12;
    return e;
  }
};

TEST(ServiceLookup, ACameraListedBeforeTheLidarFindsTheDepthServiceAtFirstUse) {
  GraphOptions options;
  options.keyframe.min_interval = 0;
  options.keyframe.max_interval = seconds(1.0);
  GraphFixture fixture(options);
  bool found_at_initialize = true;
  std::shared_ptr<DepthProvider> found_at_emit;
  std::optional<DepthEstimate> answer;
  // The camera first, as a config may list it.
  auto camera = std::make_shared<HookSensor>(modality::kVisual);
  camera->on_initialize = [&](const SensorContext& c) {
    found_at_initialize = c.services->get<DepthProvider>() != nullptr;
  };
  camera->on_emit = [&](WindowBatch&) {
    if (found_at_emit) return;
    found_at_emit = camera->context().services->get<DepthProvider>();
    const KeyframeId kf = fixture.graph->keyframes().back().id;
    if (found_at_emit) answer = found_at_emit->depthAlongRay(kf, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 50.0);
  };
  camera->initialize(SensorContext{"cam0", &fixture.states, fixture.graph.get(), &fixture.services, nullptr});
  fixture.graph->addSensor("cam0", camera);
  // Then the LiDAR, which offers the service in its initialize().
  auto lidar = std::make_shared<HookSensor>(modality::kLidar);
  lidar->on_initialize = [&](const SensorContext& c) {
    c.services->offer(DepthProvider::kName, std::make_shared<PlaneAhead>());
  };
  lidar->initialize(SensorContext{"lidar0", &fixture.states, fixture.graph.get(), &fixture.services, nullptr});
  fixture.graph->addSensor("lidar0", lidar);

  EXPECT_FALSE(found_at_initialize) << "the LiDAR had not initialised yet";
  fixture.graph->scheduleKeyframe(seconds(0.0));
  fixture.graph->solveWindow();
  ASSERT_NE(found_at_emit, nullptr);
  ASSERT_TRUE(answer);
  EXPECT_DOUBLE_EQ(answer->depth_m, 4.0);
  EXPECT_EQ(answer->support, 12);
  // A service nobody offers is nullptr, not an error.
  EXPECT_EQ(fixture.services.get<DepthProvider>() == nullptr, false);
  EXPECT_EQ(fixture.services.find("no_such_service"), nullptr);
}

}  // namespace
}  // namespace vilog::kernel::test
