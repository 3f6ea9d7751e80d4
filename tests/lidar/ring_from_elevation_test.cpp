#include "ring_from_elevation.h"

#include <algorithm>
#include <map>
#include <vector>

#include <gtest/gtest.h>

#include "lidar_test_scene.h"
#include "ring_from_scan_order.h"
#include "scan_files.h"

namespace vilog::lidar {
namespace {

// The median elevation of each ring, and every ring is non-empty.
std::vector<double> ringMedians(const PointCloud& cloud, int rings, double min_range_m) {
  std::vector<std::vector<double>> per(static_cast<std::size_t>(rings));
  for (const LidarPoint& p : cloud.points) {
    if (std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z) < min_range_m) continue;
    EXPECT_LT(p.ring, rings);
    if (p.ring < rings) per[p.ring].push_back(elevationDeg(p));
  }
  std::vector<double> medians;
  for (auto& v : per) {
    EXPECT_FALSE(v.empty());
    if (v.empty()) continue;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    medians.push_back(v[v.size() / 2]);
  }
  return medians;
}

TEST(RingFromElevation, SyntheticSixteenBeamsAreFoundExactly) {
  const std::vector<double> elevations = test::beams(16, -15.0, 15.0);
  PointCloud cloud = test::scanRoom(test::BoxRoom{}, Pose{}, elevations, 1024, 0.01);
  const std::vector<std::uint16_t> truth = [&] {
    std::vector<std::uint16_t> r;
    for (const auto& p : cloud.points) r.push_back(p.ring);
    return r;
  }();
  for (auto& p : cloud.points) p.ring = 999;
  const BeamModel model = assignRingsFromElevation(cloud);
  ASSERT_EQ(model.ringCount(), 16);
  for (int r = 0; r < 16; ++r) EXPECT_NEAR(model.elevation_deg[static_cast<std::size_t>(r)], elevations[static_cast<std::size_t>(r)], 0.05);
  for (std::size_t i = 0; i < cloud.points.size(); ++i) ASSERT_EQ(cloud.points[i].ring, truth[i]) << "point " << i;
}

TEST(RingFromElevation, FastGicpSweepHasThirtyTwoBeamsInElevationOrder) {
  PointCloud cloud = readPcd(test::sharedData("lidar/fast_gicp_pair/251370668.pcd"));
  const BeamModel model = assignRingsFromElevation(cloud);
  // The sweep's elevations fall on 32 values 1.33° apart (an HDL-32E-like head).
  EXPECT_EQ(model.ringCount(), 32);
  const std::vector<double> medians = ringMedians(cloud, model.ringCount(), 2.0);
  for (std::size_t r = 1; r < medians.size(); ++r) {
    EXPECT_GT(medians[r], medians[r - 1]) << "ring " << r;
    EXPECT_NEAR(medians[r] - medians[r - 1], 1.33, 0.1) << "ring " << r;
  }
}

TEST(RingFromElevation, KittiSweepsRingsAgreeWithTheirScanOrder) {
  for (const char* file : {"000000.bin", "000001.bin"}) {
    SCOPED_TRACE(file);
    // The reference: KITTI files hold the sweep ring after ring, 64 turns.
    PointCloud reference = readKittiBin(test::sharedData(std::string("lidar/kitti_hdl64_patchworkpp/") + file));
    ASSERT_EQ(assignRingsFromScanOrder(reference), 64);
    PointCloud cloud = reference;
    const RingFromElevationOptions options = test::kittiRingOptions();
    const BeamModel model = assignRingsFromElevation(cloud, options);
    // Elevation alone resolves most of the HDL-64E's beams, not all: the lower block's lasers
    // sit at different heights (−0.25 … +0.13 m fitted per ring), which smears a near point's
    // elevation by more than their 0.5° spacing; some beams split, some merge.
    EXPECT_NEAR(model.ringCount(), 64, 8);
    const std::vector<double> medians = ringMedians(cloud, model.ringCount(), options.min_range_m);
    for (std::size_t r = 1; r < medians.size(); ++r) EXPECT_GT(medians[r], medians[r - 1]) << "ring " << r;
    // Purity: the share of points whose derived ring's dominant scan-order ring is their own.
    std::map<std::pair<int, int>, int> joint;
    for (std::size_t i = 0; i < cloud.points.size(); ++i) ++joint[{cloud.points[i].ring, reference.points[i].ring}];
    std::map<int, int> dominant;
    for (const auto& [key, count] : joint) dominant[key.first] = std::max(dominant[key.first], count);
    double pure = 0;
    for (const auto& [ring, count] : dominant) pure += count;
    EXPECT_GT(pure / static_cast<double>(cloud.points.size()), 0.75);
    // Monotone: the derived ring of a scan-order ring's majority never goes down with it.
    std::map<int, std::pair<int, int>> majority;  // scan-order ring -> (derived ring, count)
    for (const auto& [key, count] : joint)
      if (count > majority[key.second].second) majority[key.second] = {key.first, count};
    for (int r = 1; r < 64; ++r) EXPECT_GE(majority[r].first, majority[r - 1].first) << "scan-order ring " << r;
  }
}

TEST(RingFromElevation, RefusesACloudWithNoFarPoint) {
  PointCloud cloud;
  cloud.points.push_back(LidarPoint{});
  EXPECT_THROW(findBeams(cloud), std::invalid_argument);
}

}  // namespace
}  // namespace vilog::lidar
