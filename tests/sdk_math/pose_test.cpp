// vilog::Pose (vilog/pose.h): composition, inverse, matrix and array round trips, checked
// against 4×4 homogeneous matrices built here from Rodrigues' formula.
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "vilog/pose.h"
#include "vilog/so3.h"

namespace vilog {
namespace {

Eigen::Matrix3d rodrigues(const Eigen::Vector3d& rotation_vector) {
  const double theta = rotation_vector.norm();
  if (theta == 0.0) return Eigen::Matrix3d::Identity();
  const Eigen::Vector3d a = rotation_vector / theta;
  Eigen::Matrix3d K;
  K << 0.0, -a(2), a(1), a(2), 0.0, -a(0), -a(1), a(0), 0.0;
  return Eigen::Matrix3d::Identity() + std::sin(theta) * K + (1.0 - std::cos(theta)) * K * K;
}

Eigen::Matrix4d homogeneous(const Eigen::Vector3d& rotation_vector, const Eigen::Vector3d& p) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = rodrigues(rotation_vector);
  T.topRightCorner<3, 1>() = p;
  return T;
}

Pose poseOf(const Eigen::Vector3d& rotation_vector, const Eigen::Vector3d& p) {
  return Pose(p, so3::exp(rotation_vector));
}

const Eigen::Vector3d kRotA(0.3, -1.1, 2.0);
const Eigen::Vector3d kPosA(1.0, 2.0, -3.0);
const Eigen::Vector3d kRotB(-2.5, 0.4, 0.9);
const Eigen::Vector3d kPosB(-0.5, 7.0, 0.25);

TEST(Pose, MatrixIsTheHomogeneousTransform) {
  EXPECT_LT((poseOf(kRotA, kPosA).matrix() - homogeneous(kRotA, kPosA)).norm(), 1e-14);
}

TEST(Pose, ComposeMatchesTheMatrixProduct) {
  const Pose T_a_b = poseOf(kRotA, kPosA);
  const Pose T_b_c = poseOf(kRotB, kPosB);
  const Eigen::Matrix4d expected = homogeneous(kRotA, kPosA) * homogeneous(kRotB, kPosB);
  EXPECT_LT(((T_a_b * T_b_c).matrix() - expected).norm(), 1e-13);
}

TEST(Pose, TransformsPoints) {
  const Pose T_a_b = poseOf(kRotA, kPosA);
  const Eigen::Vector3d x_b(0.7, -0.2, 5.0);
  const Eigen::Vector4d expected = homogeneous(kRotA, kPosA) * x_b.homogeneous();
  EXPECT_LT((T_a_b * x_b - expected.head<3>()).norm(), 1e-13);
}

TEST(Pose, InverseUndoesThePose) {
  const Pose T_a_b = poseOf(kRotA, kPosA);
  EXPECT_LT((T_a_b.inverse().matrix() - homogeneous(kRotA, kPosA).inverse()).norm(), 1e-13);
  EXPECT_LT(((T_a_b * T_a_b.inverse()).matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-14);
  EXPECT_LT(((T_a_b.inverse() * T_a_b).matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-14);
}

TEST(Pose, MatrixRoundTrip) {
  const Pose T = poseOf(kRotB, kPosB);
  const Pose back = Pose::fromMatrix(T.matrix());
  EXPECT_LT((back.p - T.p).norm(), 1e-15);
  EXPECT_LT((back.q.toRotationMatrix() - T.q.toRotationMatrix()).norm(), 1e-14);
  EXPECT_NEAR(back.q.norm(), 1.0, 1e-15);
}

TEST(Pose, ArrayRoundTripUsesTheKPoseLayout) {
  const Pose T = poseOf(kRotA, kPosA);
  double x[7];
  T.toArray(x);
  // [p, q(x y z w)]
  EXPECT_EQ(x[0], kPosA.x());
  EXPECT_EQ(x[2], kPosA.z());
  EXPECT_EQ(x[3], T.q.x());
  EXPECT_EQ(x[6], T.q.w());
  const Pose back = Pose::fromArray(x);
  EXPECT_EQ(back.p, T.p);
  EXPECT_EQ(back.q.coeffs(), T.q.coeffs());
}

}  // namespace
}  // namespace vilog
