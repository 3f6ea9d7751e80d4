// The SDK manifolds (vilog/manifold.h), wrapped in the kernel's ceres adapter, against Ceres'
// generic manifold invariants, and their Plus against Rodrigues' formula written here.
#include <cmath>
#include <random>
#include <vector>

#include <ceres/manifold_test_utils.h>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "state/ceres_manifold.h"
#include "vilog/manifold.h"
#include "vilog/so3.h"

namespace vilog {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTolerance = 1e-9;

// Rodrigues: R = I + sin θ K + (1 − cos θ) K² for the rotation vector θ·a (full angle θ).
Eigen::Matrix3d rodrigues(const Eigen::Vector3d& rotation_vector) {
  const double theta = rotation_vector.norm();
  if (theta == 0.0) return Eigen::Matrix3d::Identity();
  const Eigen::Vector3d a = rotation_vector / theta;
  Eigen::Matrix3d K;
  K << 0.0, -a(2), a(1), a(2), 0.0, -a(0), -a(1), a(0), 0.0;
  return Eigen::Matrix3d::Identity() + std::sin(theta) * K + (1.0 - std::cos(theta)) * K * K;
}

// The rotation matrix of a unit quaternion stored x, y, z, w, written out (not Eigen's).
Eigen::Matrix3d matrixOf(const double* q) {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  Eigen::Matrix3d R;
  R << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),  //
      2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),   //
      2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  return R;
}

class Sampler {
 public:
  explicit Sampler(unsigned seed) : rng_(seed) {}
  Eigen::Vector3d unit() {
    Eigen::Vector3d v(n_(rng_), n_(rng_), n_(rng_));
    return v.normalized();
  }
  Eigen::Vector3d rotationVector(double angle) { return angle * unit(); }
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }

 private:
  std::mt19937 rng_;
  std::normal_distribution<double> n_{0.0, 1.0};
};

ceres::Vector quaternionVector(const Eigen::Quaterniond& q) {
  ceres::Vector v(4);
  v << q.x(), q.y(), q.z(), q.w();
  return v;
}

// Test points on SO(3): random, near-π (w ≈ 0), and w < 0 representations.
std::vector<Eigen::Quaterniond> samplePoints(Sampler& s) {
  std::vector<Eigen::Quaterniond> points;
  points.push_back(Eigen::Quaterniond::Identity());
  for (int k = 0; k < 4; ++k) points.push_back(so3::exp(s.rotationVector(s.uniform(0.0, kPi))));
  for (double angle : {kPi - 1e-3, kPi - 1e-7, kPi}) {
    points.push_back(so3::exp(s.rotationVector(angle)));
  }
  for (int k = 0; k < 3; ++k) {
    Eigen::Quaterniond q = so3::exp(s.rotationVector(s.uniform(0.2, 3.0)));
    q.coeffs() = -q.coeffs();  // w < 0: the same rotation, the other representative
    points.push_back(q);
  }
  return points;
}

// The tangent deltas: small, moderate, large (below π, where Minus(Plus(x, δ), x) = δ holds).
// Not tiny: Ceres compares Minus(Plus(x, δ), x) with δ relatively, and a quaternion product's
// rounding (1e-16 absolute) is 1e-7 of a 1e-9 δ (TinyDeltasRoundTripToRounding covers those).
std::vector<Eigen::Vector3d> sampleDeltas(Sampler& s) {
  return {s.rotationVector(1e-4), s.rotationVector(0.3), s.rotationVector(1.5),
          s.rotationVector(3.0)};
}

// y's representative on x's side: Minus(y, x) is the shortest rotation, so Plus(x, Minus(y, x))
// reproduces the rotation y with the sign of x; Ceres compares ambient vectors, and q ≡ −q on
// SO(3). (PlusOfMinusIsTheSameRotationForEitherSign checks the other sign.)
Eigen::Quaterniond onTheSideOf(const Eigen::Quaterniond& x, Eigen::Quaterniond y) {
  if ((y * x.conjugate()).w() < 0.0) y.coeffs() = -y.coeffs();
  return y;
}

void expectInvariants(const ceres::Manifold& manifold, const ceres::Vector& x,
                      const ceres::Vector& delta, const ceres::Vector& y) {
  using namespace ceres;  // the matchers of manifold_test_utils.h
  EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, kTolerance);
}

TEST(So3Manifold, CeresInvariantsHold) {
  kernel::ManifoldSet set;
  Sampler s(1);
  const ceres::Manifold& manifold = *set.so3();
  ASSERT_EQ(manifold.AmbientSize(), 4);
  ASSERT_EQ(manifold.TangentSize(), 3);
  for (const Eigen::Quaterniond& x : samplePoints(s)) {
    for (const Eigen::Vector3d& delta : sampleDeltas(s)) {
      const Eigen::Quaterniond y = onTheSideOf(x, so3::exp(s.rotationVector(s.uniform(0.0, 3.1))));
      SCOPED_TRACE(testing::Message() << "x = " << x.coeffs().transpose()
                                      << " delta = " << delta.transpose());
      expectInvariants(manifold, quaternionVector(x), delta, quaternionVector(y));
    }
  }
}

TEST(PoseManifold, CeresInvariantsHold) {
  kernel::ManifoldSet set;
  Sampler s(2);
  const ceres::Manifold& manifold = *set.pose();
  ASSERT_EQ(manifold.AmbientSize(), 7);
  ASSERT_EQ(manifold.TangentSize(), 6);
  for (const Eigen::Quaterniond& qx : samplePoints(s)) {
    for (const Eigen::Vector3d& dtheta : sampleDeltas(s)) {
      const Eigen::Quaterniond qy = onTheSideOf(qx, so3::exp(s.rotationVector(s.uniform(0.0, 3.1))));
      ceres::Vector x(7), delta(6), y(7);
      x << 10.0 * s.unit(), quaternionVector(qx);
      delta << s.uniform(0.0, 3.0) * s.unit(), dtheta;
      y << -5.0 * s.unit(), quaternionVector(qy);
      SCOPED_TRACE(testing::Message() << "x = " << x.transpose() << " delta = " << delta.transpose());
      expectInvariants(manifold, x, delta, y);
    }
  }
}

TEST(EuclideanManifold, CeresInvariantsHold) {
  kernel::ManifoldSet set;
  Sampler s(3);
  const ceres::Manifold& manifold = *set.euclidean(5);
  ASSERT_EQ(manifold.AmbientSize(), 5);
  ASSERT_EQ(manifold.TangentSize(), 5);
  for (int k = 0; k < 5; ++k) {
    ceres::Vector x(5), delta(5), y(5);
    for (int i = 0; i < 5; ++i) {
      x(i) = s.uniform(-100.0, 100.0);
      delta(i) = s.uniform(-1.0, 1.0);
      y(i) = s.uniform(-100.0, 100.0);
    }
    expectInvariants(manifold, x, delta, y);
  }
}

TEST(ManifoldSet, SharesOneInstancePerKindAndSize) {
  kernel::ManifoldSet set;
  EXPECT_EQ(set.get(ManifoldKind::kSO3, 0), set.so3());
  EXPECT_EQ(set.get(ManifoldKind::kPose, 99), set.pose());
  EXPECT_EQ(set.euclidean(3), set.get(ManifoldKind::kEuclidean, 3));
  EXPECT_NE(set.euclidean(3), set.euclidean(9));
  EXPECT_EQ(set.euclidean(9)->AmbientSize(), 9);
  EXPECT_EQ(set.euclidean(9)->kind(), ManifoldKind::kEuclidean);
  EXPECT_THROW(set.euclidean(0), std::invalid_argument);
  EXPECT_THROW(set.get(ManifoldKind::kEuclidean, -2), std::invalid_argument);
}

TEST(So3Manifold, PlusIsLeftPerturbationWithTheFullAngle) {
  Sampler s(4);
  const SO3Manifold manifold;
  for (const Eigen::Quaterniond& q : samplePoints(s)) {
    for (double angle : {1e-8, 0.1, 1.0, kPi / 2.0, 3.0, kPi - 1e-6}) {
      const Eigen::Vector3d delta = s.rotationVector(angle);
      const double x[4] = {q.x(), q.y(), q.z(), q.w()};
      double out[4];
      ASSERT_TRUE(manifold.plus(x, delta.data(), out));
      // R(q') = Rodrigues(δθ) · R(q): left, and δθ's norm is the rotation angle.
      EXPECT_LT((matrixOf(out) - rodrigues(delta) * matrixOf(x)).norm(), 1e-14);
      EXPECT_NEAR(std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3]),
                  1.0, 1e-15);
    }
  }
}

TEST(So3Manifold, PlusKeepsTheSignOfTheRepresentative) {
  // Plus(q, 0) is q itself, also for w < 0 (Ceres checks Plus(x, 0) == x on ambient values).
  const SO3Manifold manifold;
  const double x[4] = {0.1, -0.7, 0.2, -std::sqrt(1.0 - 0.01 - 0.49 - 0.04)};
  const double zero[3] = {0.0, 0.0, 0.0};
  double out[4];
  ASSERT_TRUE(manifold.plus(x, zero, out));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(out[i], x[i], 1e-16);
}

TEST(So3Manifold, MinusIsTheShortestRotationForEitherSign) {
  Sampler s(5);
  const SO3Manifold manifold;
  for (int k = 0; k < 20; ++k) {
    const Eigen::Quaterniond qx = so3::exp(s.rotationVector(s.uniform(0.0, kPi)));
    const Eigen::Vector3d rel = s.rotationVector(s.uniform(0.0, 3.1));
    Eigen::Quaterniond qy = so3::exp(rel) * qx;
    for (int sign : {1, -1}) {
      qy.coeffs() *= sign;
      const double x[4] = {qx.x(), qx.y(), qx.z(), qx.w()};
      const double y[4] = {qy.x(), qy.y(), qy.z(), qy.w()};
      double d[3];
      ASSERT_TRUE(manifold.minus(y, x, d));
      EXPECT_LT((Eigen::Vector3d(d[0], d[1], d[2]) - rel).norm(), 1e-12);
      // Plus(x, Minus(y, x)) is the rotation y (up to the sign of its representative).
      double back[4];
      ASSERT_TRUE(manifold.plus(x, d, back));
      EXPECT_LT((matrixOf(back) - matrixOf(y)).norm(), 1e-12);
    }
  }
}

TEST(So3Manifold, TinyDeltasRoundTripToRounding) {
  Sampler s(8);
  const SO3Manifold manifold;
  for (const Eigen::Quaterniond& q : samplePoints(s)) {
    for (double angle : {1e-15, 1e-12, 1e-9, 1e-7}) {
      const Eigen::Vector3d delta = s.rotationVector(angle);
      const double x[4] = {q.x(), q.y(), q.z(), q.w()};
      double moved[4];
      double back[3];
      ASSERT_TRUE(manifold.plus(x, delta.data(), moved));
      ASSERT_TRUE(manifold.minus(moved, x, back));
      EXPECT_LT((Eigen::Vector3d(back[0], back[1], back[2]) - delta).norm(), 1e-15) << angle;
    }
  }
}

TEST(So3Manifold, PlusRejectsANonFiniteDelta) {
  const SO3Manifold manifold;
  const double x[4] = {0.0, 0.0, 0.0, 1.0};
  const double delta[3] = {0.0, std::nan(""), 0.0};
  double out[4];
  EXPECT_FALSE(manifold.plus(x, delta, out));
}

TEST(PoseManifold, PlusMovesPositionAndRotatesOnTheLeft) {
  Sampler s(6);
  const PoseManifold manifold;
  const Eigen::Quaterniond q = so3::exp(s.rotationVector(2.0));
  const double x[7] = {1.0, -2.0, 3.0, q.x(), q.y(), q.z(), q.w()};
  const double delta[6] = {0.1, 0.2, -0.3, 0.5, -0.4, 0.25};
  double out[7];
  ASSERT_TRUE(manifold.plus(x, delta, out));
  EXPECT_NEAR(out[0], 1.1, 1e-15);
  EXPECT_NEAR(out[1], -1.8, 1e-15);
  EXPECT_NEAR(out[2], 2.7, 1e-15);
  EXPECT_LT((matrixOf(out + 3) - rodrigues(Eigen::Vector3d(0.5, -0.4, 0.25)) * matrixOf(x + 3))
                .norm(),
            1e-14);
  double back[6];
  ASSERT_TRUE(manifold.minus(out, x, back));
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(back[i], delta[i], 1e-14);
}

TEST(ManifoldSizes, PerKind) {
  EXPECT_EQ(ambientSize(ManifoldKind::kSO3, 0), 4);
  EXPECT_EQ(tangentSize(ManifoldKind::kSO3, 0), 3);
  EXPECT_EQ(ambientSize(ManifoldKind::kPose, 0), 7);
  EXPECT_EQ(tangentSize(ManifoldKind::kPose, 0), 6);
  EXPECT_EQ(ambientSize(ManifoldKind::kEuclidean, 9), 9);
  EXPECT_EQ(tangentSize(ManifoldKind::kEuclidean, 9), 9);
}

}  // namespace
}  // namespace vilog
