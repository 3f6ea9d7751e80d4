// DepthPriorFactor (the LiDAR depth of a feature as a prior on its inverse depth, issue 12): zero
// residual at the measured depth, whitened by σ_λ = σ_Z / Z², its Jacobian against central
// differences (explicitly and through the kit's factor checks), bad input refused; and the
// conversion of a depth along a camera ray given in a keyframe's body frame (what the
// depth_provider answers) to the camera-frame Z of the anchor: on the anchor keyframe itself and
// on another keyframe near it, against a ray-plane intersection of a synthetic scene.
#include "depth_prior_factor.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "state/state_registry.h"
#include "vilog/conformance/factor_checks.h"
#include "vilog/state_names.h"

namespace vilog::camera {
namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector2d;
using Eigen::Vector3d;

const std::string kCam = "cam0";
const std::string kFeature = state_names::feature(kCam, 7);
constexpr KeyframeId kAnchor = 4;

Pose cameraMountTruth() {
  // urban's T_b_c (configs/sim/urban.yaml): the camera looking forward of a front-right-down IMU.
  Matrix3d R;
  R << 0.00549192, -0.00206914, 0.99998278, 0.99998051, -0.00295932, -0.00549803, 0.00297065,
      0.99999348, 0.00205284;
  return Pose(Vector3d(0.09, -0.2, -0.054), Quaterniond(R).normalized());
}

// The distance along the ray (o, unit d) to the plane n·x = c: what the LiDAR's ray depth is.
double rayPlane(const Vector3d& o, const Vector3d& d, const Vector3d& n, double c) {
  return (c - n.dot(o)) / n.dot(d);
}

class DepthPriorFactorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    double x[7];
    Pose().toArray(x);
    registry_.create(state_names::navPose(kAnchor), ManifoldKind::kPose, 0, x, "kernel", kAnchor);
    registry_.create(kFeature, ManifoldKind::kEuclidean, 1, &lambda_, kCam, kAnchor);
  }
  double evaluate(const DepthPriorFactor& f, double lambda, double* jacobian = nullptr) {
    const double* p[1] = {&lambda};
    double e = 0.0;
    double* J[1] = {jacobian};
    EXPECT_TRUE(f.evaluate(p, &e, jacobian != nullptr ? J : nullptr));
    return e;
  }
  double lambda_ = 1.0 / 12.5;
  kernel::StateRegistryImpl registry_;
};

TEST_F(DepthPriorFactorTest, ZeroAtTheMeasuredDepthWhitenedBySigmaOverZSquared) {
  const double z = 12.5, sigma = 0.04;
  const DepthPriorFactor f(kFeature, kAnchor, z, sigma);
  EXPECT_EQ(f.modality(), modality::kVisual);
  EXPECT_EQ(f.keyframe(), kAnchor);
  EXPECT_EQ(f.residualDim(), 1);
  ASSERT_EQ(f.blocks().size(), 1u);
  EXPECT_EQ(f.blocks()[0], kFeature);
  EXPECT_NEAR(evaluate(f, 1.0 / z), 0.0, 1e-12);
  EXPECT_NEAR(f.sigmaInverseDepth(), sigma / (z * z), 1e-15);
  // One σ_Z nearer: first order, e ≈ 1 (exactly Z / (Z − σ)).
  EXPECT_NEAR(evaluate(f, 1.0 / (z - sigma)), z / (z - sigma), 1e-9);
}

TEST_F(DepthPriorFactorTest, JacobianAgainstCentralDifferences) {
  const DepthPriorFactor f(kFeature, kAnchor, 12.5, 0.04);
  for (const double lambda : {1.0 / 12.5, 0.05, 0.2, 1.3}) {
    double J = 0.0;
    evaluate(f, lambda, &J);
    const double h = 1e-6 * lambda;
    const double numeric = (evaluate(f, lambda + h) - evaluate(f, lambda - h)) / (2.0 * h);
    EXPECT_NEAR(J, numeric, 1e-6 * std::abs(numeric)) << "lambda " << lambda;
  }
  conformance::FactorCheckOptions options;
  options.expected_residual_dim = 1;
  registry_.find(kFeature)[0] = 1.0 / 12.5;  // the measured depth: the zero-residual check holds
  conformance::Report report = conformance::checkFactor(f, registry_, options);
  EXPECT_TRUE(report.allPassed()) << report.format();
  registry_.find(kFeature)[0] = 0.3;
  options.expect_zero_residual = false;
  report = conformance::checkFactor(f, registry_, options);
  EXPECT_TRUE(report.allPassed()) << report.format();
}

TEST_F(DepthPriorFactorTest, BadInputRefused) {
  EXPECT_THROW(DepthPriorFactor(kFeature, kAnchor, 0.0, 0.04), std::invalid_argument);
  EXPECT_THROW(DepthPriorFactor(kFeature, kAnchor, -3.0, 0.04), std::invalid_argument);
  EXPECT_THROW(DepthPriorFactor(kFeature, kAnchor, 5.0, 0.0), std::invalid_argument);
  EXPECT_THROW(DepthPriorFactor(kFeature, kAnchor, std::nan(""), 0.04), std::invalid_argument);
  EXPECT_THROW(DepthPriorFactor(kFeature, kAnchor, 5.0, INFINITY), std::invalid_argument);
  const DepthPriorFactor f(kFeature, kAnchor, 5.0, 0.04);
  const double lambda = std::nan("");
  const double* p[1] = {&lambda};
  double e = 0.0;
  EXPECT_FALSE(f.evaluate(p, &e, nullptr));
}

// A wall in front of the camera, seen off-axis: the depth along the ray cast from the anchor's
// body frame (origin the camera centre through T_b_c) is longer than the point's camera Z by
// |m| = |(x, y, 1)|; converted, it is Z exactly, and σ scales alike.
TEST(CameraDepthAlongRay, TheAnchorsBodyRayGivesTheCameraZ) {
  const Pose T_b_c = cameraMountTruth();
  for (const Vector3d& p_c : {Vector3d(0.0, 0.0, 9.0), Vector3d(-3.1, 1.7, 7.4), Vector3d(6.0, -4.0, 8.0)}) {
    const Vector2d bearing(p_c.x() / p_c.z(), p_c.y() / p_c.z());
    const BodyRay ray = cameraRayInBody(T_b_c, bearing);
    EXPECT_NEAR(ray.direction_k.norm(), 1.0, 1e-12);
    EXPECT_NEAR((ray.origin_k - T_b_c.p).norm(), 0.0, 1e-12);
    // A plane through the point in b (tilted: not facing the ray).
    const Vector3d p_b = T_b_c * p_c;
    const Vector3d n = Vector3d(0.9, 0.3, -0.2).normalized();
    const double t = rayPlane(ray.origin_k, ray.direction_k, n, n.dot(p_b));
    EXPECT_NEAR(t, p_c.norm(), 1e-9);
    const CameraDepth z = cameraDepthAlongRay(t, 0.05, bearing);
    EXPECT_NEAR(z.z_m, p_c.z(), 1e-9);
    EXPECT_NEAR(z.sigma_m, 0.05 * p_c.z() / p_c.norm(), 1e-12);
  }
}

// The LiDAR's map at another keyframe k, 23 ms and 0.3 m from the anchor a and turned a little:
// the ray put into b_k through T_k_a · T_b_c meets the same point, and gives the anchor's Z.
TEST(CameraDepthAlongRay, AnotherKeyframesBodyRayGivesTheAnchorsCameraZ) {
  const Pose T_b_c = cameraMountTruth();
  const Pose T_w_a(Vector3d(10.0, 4.0, -1.2), Quaterniond(Eigen::AngleAxisd(0.7, Vector3d::UnitZ())));
  const Pose T_w_k(Vector3d(10.25, 4.17, -1.21),
                   Quaterniond(Eigen::AngleAxisd(0.71, Vector3d(0.05, 0.02, 1.0).normalized())));
  const Pose T_k_c = T_w_k.inverse() * T_w_a * T_b_c;
  const Vector3d p_c(2.2, -0.8, 14.0);
  const Vector2d bearing(p_c.x() / p_c.z(), p_c.y() / p_c.z());
  const BodyRay ray = cameraRayInBody(T_k_c, bearing);
  const Vector3d p_k = T_k_c * p_c;
  const Vector3d n = Vector3d(-1.0, 0.2, 0.1).normalized();
  const double t = rayPlane(ray.origin_k, ray.direction_k, n, n.dot(p_k));
  EXPECT_NEAR((ray.origin_k + t * ray.direction_k - p_k).norm(), 0.0, 1e-9);
  EXPECT_NEAR(cameraDepthAlongRay(t, 0.05, bearing).z_m, p_c.z(), 1e-9);
  // The body frame's origin is not the camera's: the naive Z of the point in b_k is not it.
  EXPECT_GT(std::abs(p_k.norm() - p_c.z()), 0.01);
}

}  // namespace
}  // namespace vilog::camera
