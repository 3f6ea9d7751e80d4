// depthAlongRay (plugins/lidar/ray_depth.h) on synthetic maps in a LiDAR frame l that is turned
// and shifted against the body frame b the rays are given in: the depth and normal of a wall, a
// σ that is neither optimistic nor pessimistic on a noisy wall (head-on and oblique), the
// nearest surface along the ray, and nothing for grazing rays, walls behind the origin or beyond
// the range, corners, blobs, lines and too few points.
#include "ray_depth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "vilog/pose.h"

namespace vilog::lidar {
namespace {

constexpr double kDeg = M_PI / 180.0;

// l against b: l's x axis forward, z down (as the urban suite mounts it), 5 cm and 6 cm off.
Pose Tbl() {
  Pose T;
  T.q = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()) *
                           Eigen::AngleAxisd(3.0 * kDeg, Eigen::Vector3d::UnitZ()));
  T.p = Eigen::Vector3d(0.04, -0.02, -0.06);
  return T;
}

void add(PointCloud& cloud, const Eigen::Vector3d& p, int ring = 0) {
  LidarPoint q;
  q.ring = static_cast<std::uint16_t>(ring);
  q.x = static_cast<float>(p.x());
  q.y = static_cast<float>(p.y());
  q.z = static_cast<float>(p.z());
  cloud.points.push_back(q);
}

// A wall in l: the points c + a·u + b·v on a grid of `step` over [-half, half]², each moved
// off the plane by N(0, noise) along its normal u × v; each value of b a ring.
PointCloud wall(const Eigen::Vector3d& c, const Eigen::Vector3d& u, const Eigen::Vector3d& v, double half, double step,
                double noise = 0.0, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const Eigen::Vector3d n = u.cross(v).normalized();
  PointCloud cloud;
  for (double a = -half; a <= half + 1e-9; a += step) {
    int ring = 0;
    for (double b = -half; b <= half + 1e-9; b += step) add(cloud, c + a * u + b * v + noise * n01(rng) * n, ring++);
  }
  return cloud;
}

// The ray from b's origin area towards the point p_l of l, in b.
struct Ray {
  Eigen::Vector3d o_b, d_b;
};
Ray rayTo(const Eigen::Vector3d& o_b, const Eigen::Vector3d& p_l) {
  const Eigen::Vector3d p_b = Tbl() * p_l;
  return {o_b, (p_b - o_b).normalized()};
}

// The true distance along the ray to the plane through c_l with normal n_l (both in l).
double trueDepth(const Ray& ray, const Eigen::Vector3d& c_l, const Eigen::Vector3d& n_l) {
  const Eigen::Vector3d c_b = Tbl() * c_l, n_b = Tbl().q * n_l;
  return n_b.dot(c_b - ray.o_b) / n_b.dot(ray.d_b);
}

const Eigen::Vector3d kOrigin_b(0.09, -0.2, -0.05);  // a camera's place in b

TEST(RayDepth, AFacingWallGivesItsDepthAndItsNormalTowardsTheOrigin) {
  // The wall x_l = 10 m, points every 0.2 m.
  const PointCloud map = wall({10, 0, 0}, {0, 1, 0}, {0, 0, 1}, 4.0, 0.2);
  const Ray ray = rayTo(kOrigin_b, {10.0, 0.73, -0.41});
  const RayDepthResult r = depthAlongRay(map, Tbl(), ray.o_b, ray.d_b, 50.0, RayDepthOptions{});
  ASSERT_EQ(r.outcome, RayDepthOutcome::kAnswered);
  EXPECT_NEAR(r.depth_m, trueDepth(ray, {10, 0, 0}, {1, 0, 0}), 1e-4);
  // The normal in b, towards the origin: the wall's −x_l.
  EXPECT_NEAR((r.normal - Tbl().q * Eigen::Vector3d(-1, 0, 0)).norm(), 0.0, 1e-5);
  EXPECT_LT(r.normal.dot(ray.d_b), 0.0);
  EXPECT_GE(r.support, RayDepthOptions{}.min_support);
  EXPECT_EQ(r.support, r.near_ray);  // one surface near the ray: all of it is fitted
  EXPECT_LT(r.sigma_m, 1e-3);        // noise-free: only the points' float rounding
}

// Over many noisy walls: |error| ≤ 2σ for about 95 % of the rays (a σ too large would put
// nearly all inside, one too small far fewer); head-on and at 50° incidence (without the σ's
// 1 / cos, 1.56 at 50°, only ~80 % would be inside).
void expectCalibrated(double incidence_deg) {
  const double noise = 0.03;
  int inside = 0, total = 0;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> off(-1.5, 1.5);
  double sigma_sum = 0.0;
  for (int k = 0; k < 400; ++k) {
    // The wall through (12, 0, 0) turned about z_l by the incidence, seen from near l's origin.
    const double a = incidence_deg * kDeg;
    const Eigen::Vector3d n(std::cos(a), std::sin(a), 0.0);
    const Eigen::Vector3d u(-std::sin(a), std::cos(a), 0.0), v(0, 0, 1);
    const Eigen::Vector3d c(12, 0, 0);
    const PointCloud map = wall(c, u, v, 6.0, 0.25, noise, 100u + static_cast<unsigned>(k));
    // Aim along l's x axis (so the incidence is the wall's turn), from a point beside it.
    const Eigen::Vector3d o_l(0.0, off(rng) * 0.3, off(rng) * 0.3);
    const Eigen::Vector3d o_b = Tbl() * o_l;
    const Eigen::Vector3d d_b = Tbl().q * Eigen::Vector3d(1, 0, 0);
    const RayDepthResult r = depthAlongRay(map, Tbl(), o_b, d_b, 50.0, RayDepthOptions{});
    ASSERT_EQ(r.outcome, RayDepthOutcome::kAnswered) << "draw " << k;
    const double truth = n.dot(c - o_l) / n.dot(Eigen::Vector3d(1, 0, 0));
    inside += std::abs(r.depth_m - truth) <= 2.0 * r.sigma_m;
    sigma_sum += r.sigma_m;
    ++total;
  }
  const double fraction = static_cast<double>(inside) / total;
  std::cout << "[ info ] incidence " << incidence_deg << " deg: " << 100.0 * fraction
            << " % within 2 sigma, mean sigma " << 1e3 * sigma_sum / total << " mm\n";
  EXPECT_GT(fraction, 0.90);
  EXPECT_LT(fraction, 0.99);
}

TEST(RayDepth, SigmaIsCalibratedOnANoisyFacingWall) { expectCalibrated(0.0); }
TEST(RayDepth, SigmaIsCalibratedOnANoisyObliqueWall) { expectCalibrated(50.0); }

TEST(RayDepth, GrazingRaysGetNothing) {
  // The ground z_l = 1.5 (l is z-down: 1.5 m below), a ray 5° below the horizon: 85° incidence.
  const PointCloud map = wall({12, 0, 1.5}, {1, 0, 0}, {0, 1, 0}, 12.0, 0.2);
  const Eigen::Vector3d d_l(std::cos(5 * kDeg), 0.0, std::sin(5 * kDeg));
  const Eigen::Vector3d o_b = Tbl() * Eigen::Vector3d::Zero(), d_b = Tbl().q * d_l;
  EXPECT_EQ(depthAlongRay(map, Tbl(), o_b, d_b, 50.0, RayDepthOptions{}).outcome, RayDepthOutcome::kGrazing);
  // Steeper, 30° below the horizon (60° incidence): answered, 1.5 / sin 30° = 3 m.
  const Eigen::Vector3d steep_l(std::cos(30 * kDeg), 0.0, std::sin(30 * kDeg));
  const RayDepthResult r = depthAlongRay(map, Tbl(), o_b, Tbl().q * steep_l, 50.0, RayDepthOptions{});
  ASSERT_EQ(r.outcome, RayDepthOutcome::kAnswered);
  EXPECT_NEAR(r.depth_m, 3.0, 1e-4);
}

TEST(RayDepth, AWallBehindTheOriginOrBeyondTheRangeGivesNothing) {
  const PointCloud map = wall({10, 0, 0}, {0, 1, 0}, {0, 0, 1}, 4.0, 0.2);
  const Eigen::Vector3d d_b = Tbl().q * Eigen::Vector3d::UnitX();
  // Looking away from the wall.
  const Eigen::Vector3d o_b = Tbl() * Eigen::Vector3d::Zero();
  EXPECT_EQ(depthAlongRay(map, Tbl(), o_b, -d_b, 50.0, RayDepthOptions{}).outcome, RayDepthOutcome::kTooFewPoints);
  // Standing past the wall, looking on.
  const Eigen::Vector3d past_b = Tbl() * Eigen::Vector3d(11.0, 0.0, 0.0);
  EXPECT_EQ(depthAlongRay(map, Tbl(), past_b, d_b, 50.0, RayDepthOptions{}).outcome, RayDepthOutcome::kTooFewPoints);
  // The wall at 10 m: beyond an 8 m range, within a 12 m one.
  EXPECT_NE(depthAlongRay(map, Tbl(), o_b, d_b, 8.0, RayDepthOptions{}).outcome, RayDepthOutcome::kAnswered);
  const RayDepthResult within = depthAlongRay(map, Tbl(), o_b, d_b, 12.0, RayDepthOptions{});
  ASSERT_EQ(within.outcome, RayDepthOutcome::kAnswered);
  EXPECT_NEAR(within.depth_m, 10.0, 1e-4);  // the ray starts at l's origin along x_l
}

TEST(RayDepth, CornersBlobsAndLinesFitNoPlane) {
  const Eigen::Vector3d o_b = Tbl() * Eigen::Vector3d::Zero(), d_b = Tbl().q * Eigen::Vector3d::UnitX();
  // Two walls meeting at the ray: x = 10 − y for y ≥ 0 and x = 10 + y for y < 0 (a 90° corner
  // pointing at the origin).
  PointCloud corner;
  for (double y = -1.0; y <= 1.0 + 1e-9; y += 0.1) {
    int ring = 0;
    for (double z = -1.0; z <= 1.0 + 1e-9; z += 0.1) add(corner, {10.0 - std::abs(y), y, z}, ring++);
  }
  EXPECT_EQ(depthAlongRay(corner, Tbl(), o_b, d_b, 50.0, RayDepthOptions{}).outcome, RayDepthOutcome::kNotPlanar);
  // A blob (a bush): points spread evenly in a 0.6 m ball around (10, 0, 0).
  PointCloud blob;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int k = 0; k < 60; ++k) add(blob, {10.0 + u(rng), u(rng), u(rng)}, k % 4);
  EXPECT_EQ(depthAlongRay(blob, Tbl(), o_b, d_b, 50.0, RayDepthOptions{}).outcome, RayDepthOutcome::kNotPlanar);
  // Collinear points (any plane through the line fits them), said to be of two rings.
  PointCloud line;
  int k = 0;
  for (double y = -1.0; y <= 1.0 + 1e-9; y += 0.05) add(line, {10.0, y, 0.02}, k++ % 2);
  EXPECT_EQ(depthAlongRay(line, Tbl(), o_b, d_b, 50.0, RayDepthOptions{}).outcome, RayDepthOutcome::kNotPlanar);
}

TEST(RayDepth, TooFewPointsNearTheRayGiveNothing) {
  // A wall sampled every 0.5 m: the cone's 0.6 m radius at 10 m holds 5 < min_support 6 of them.
  const PointCloud map = wall({10, 0, 0}, {0, 1, 0}, {0, 0, 1}, 4.0, 0.5);
  const Eigen::Vector3d o_b = Tbl() * Eigen::Vector3d::Zero(), d_b = Tbl().q * Eigen::Vector3d::UnitX();
  const RayDepthResult r = depthAlongRay(map, Tbl(), o_b, d_b, 50.0, RayDepthOptions{});
  EXPECT_EQ(r.outcome, RayDepthOutcome::kTooFewPoints);
  EXPECT_EQ(r.near_ray, 5);
  // A wider cone finds enough.
  RayDepthOptions wide;
  wide.radius_m = 1.2;
  EXPECT_EQ(depthAlongRay(map, Tbl(), o_b, d_b, 50.0, wide).outcome, RayDepthOutcome::kAnswered);
}

TEST(RayDepth, TheNearestSurfaceAlongTheRayIsTheOneFitted) {
  // A wall at 10 m, a sign board 1 × 1 m at 5 m in front of it.
  PointCloud map = wall({10, 0, 0}, {0, 1, 0}, {0, 0, 1}, 4.0, 0.2);
  const PointCloud board = wall({5, 0, 0}, {0, 1, 0}, {0, 0, 1}, 0.5, 0.1);
  map.points.insert(map.points.end(), board.points.begin(), board.points.end());
  const Eigen::Vector3d o_b = Tbl() * Eigen::Vector3d::Zero(), d_b = Tbl().q * Eigen::Vector3d::UnitX();
  const RayDepthResult r = depthAlongRay(map, Tbl(), o_b, d_b, 50.0, RayDepthOptions{});
  ASSERT_EQ(r.outcome, RayDepthOutcome::kAnswered);
  EXPECT_NEAR(r.depth_m, 5.0, 1e-4);
  // The board's points within the cone's radius at 5 m (0.3 + 0.03 · 5 m of the ray x_l).
  int in_cone = 0;
  for (const LidarPoint& p : board.points) in_cone += std::hypot(p.y, p.z) <= 0.45;
  EXPECT_EQ(r.support, in_cone);
  // Past the board's edge the wall is the nearest surface.
  const Eigen::Vector3d beside_l(10.0, 2.5, 0.0);
  const Eigen::Vector3d d2_b = (Tbl() * beside_l - o_b).normalized();
  const RayDepthResult r2 = depthAlongRay(map, Tbl(), o_b, d2_b, 50.0, RayDepthOptions{});
  ASSERT_EQ(r2.outcome, RayDepthOutcome::kAnswered);
  EXPECT_NEAR(r2.depth_m, beside_l.norm(), 1e-3);
  // A return at 3 m on the ray (a thin pole, a stray return) hides the board: nothing, rather
  // than the surface behind it.
  add(map, {3.0, 0.05, 0.0});
  EXPECT_EQ(depthAlongRay(map, Tbl(), o_b, d_b, 50.0, RayDepthOptions{}).outcome, RayDepthOutcome::kTooFewPoints);
}

TEST(RayDepth, OneRingGivesNothingAndAPlaneIsNotExtrapolated) {
  const Eigen::Vector3d o_b = Tbl() * Eigen::Vector3d::Zero();
  // An arc of one ring on the ground (z_l = 1.5, l z-down), 3.2 m out: curved, so not a line,
  // but its plane would be tilted by its curvature alone.
  PointCloud arc;
  for (double a = -0.3; a <= 0.3 + 1e-9; a += 0.02) add(arc, {3.2 * std::cos(a), 3.2 * std::sin(a), 1.5}, 0);
  const Eigen::Vector3d d_l = Eigen::Vector3d(3.2, 0.0, 1.5).normalized();
  EXPECT_EQ(depthAlongRay(arc, Tbl(), o_b, Tbl().q * d_l, 50.0, RayDepthOptions{}).outcome,
            RayDepthOutcome::kTooFewPoints);
  RayDepthOptions one_ring;
  one_ring.min_rings = 1;
  EXPECT_NE(depthAlongRay(arc, Tbl(), o_b, Tbl().q * d_l, 50.0, one_ring).outcome, RayDepthOutcome::kTooFewPoints);
  // A facade whose top edge is at z_l = -1 (l z-down: 1 m above the sensor): a ray passing
  // 0.2 m above the edge has facade points within its cone, but meets nothing.
  PointCloud facade;
  for (double y = -3.0; y <= 3.0 + 1e-9; y += 0.2) {
    int ring = 0;
    for (double z = 1.0; z >= -1.0 - 1e-9; z -= 0.2) add(facade, {12.0, y, z}, ring++);
  }
  const Eigen::Vector3d over_l = Eigen::Vector3d(12.0, 0.0, -1.2).normalized();
  EXPECT_EQ(depthAlongRay(facade, Tbl(), o_b, Tbl().q * over_l, 50.0, RayDepthOptions{}).outcome,
            RayDepthOutcome::kOutOfRange);
  const Eigen::Vector3d under_l = Eigen::Vector3d(12.0, 0.0, -0.9).normalized();
  const RayDepthResult under = depthAlongRay(facade, Tbl(), o_b, Tbl().q * under_l, 50.0, RayDepthOptions{});
  ASSERT_EQ(under.outcome, RayDepthOutcome::kAnswered);
  EXPECT_NEAR(under.depth_m, Eigen::Vector3d(12.0, 0.0, -0.9).norm(), 1e-4);
}

TEST(RayDepth, NonFiniteInputGivesNothing) {
  const PointCloud map = wall({10, 0, 0}, {0, 1, 0}, {0, 0, 1}, 4.0, 0.2);
  const Eigen::Vector3d o_b = Tbl() * Eigen::Vector3d::Zero(), d_b = Tbl().q * Eigen::Vector3d::UnitX();
  const double nan = std::nan("");
  EXPECT_EQ(depthAlongRay(map, Tbl(), {nan, 0, 0}, d_b, 50.0, {}).outcome, RayDepthOutcome::kBadInput);
  EXPECT_EQ(depthAlongRay(map, Tbl(), o_b, {nan, 0, 0}, 50.0, {}).outcome, RayDepthOutcome::kBadInput);
  EXPECT_EQ(depthAlongRay(map, Tbl(), o_b, d_b, nan, {}).outcome, RayDepthOutcome::kBadInput);
  EXPECT_EQ(depthAlongRay(map, Tbl(), o_b, d_b, 0.0, {}).outcome, RayDepthOutcome::kBadInput);
  EXPECT_EQ(depthAlongRay(PointCloud{}, Tbl(), o_b, d_b, 50.0, {}).outcome, RayDepthOutcome::kTooFewPoints);
}

}  // namespace
}  // namespace vilog::lidar
