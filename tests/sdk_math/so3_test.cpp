// SO(3) helpers (vilog/so3.h) against formulas written here independently: Rodrigues' rotation
// formula, central differences of exp, and the 2π periodicity of the rotation vector.
#include <cmath>
#include <random>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "vilog/so3.h"

namespace vilog {
namespace {

constexpr double kPi = 3.14159265358979323846;

// R = I + sin θ K + (1 − cos θ) K², K the skew matrix of the unit axis; written out entry by
// entry so it shares nothing with so3::hat.
Eigen::Matrix3d rodrigues(const Eigen::Vector3d& rotation_vector) {
  const double theta = rotation_vector.norm();
  if (theta == 0.0) return Eigen::Matrix3d::Identity();
  const Eigen::Vector3d a = rotation_vector / theta;
  Eigen::Matrix3d K;
  K(0, 0) = 0.0;
  K(0, 1) = -a(2);
  K(0, 2) = a(1);
  K(1, 0) = a(2);
  K(1, 1) = 0.0;
  K(1, 2) = -a(0);
  K(2, 0) = -a(1);
  K(2, 1) = a(0);
  K(2, 2) = 0.0;
  return Eigen::Matrix3d::Identity() + std::sin(theta) * K + (1.0 - std::cos(theta)) * K * K;
}

Eigen::Vector3d randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d v(n(rng), n(rng), n(rng));
  return v.normalized();
}

// Rotation vectors of many sizes, incl. tiny ones and ones near π.
std::vector<Eigen::Vector3d> sampleRotationVectors() {
  std::mt19937 rng(42);
  std::vector<Eigen::Vector3d> out;
  for (double angle : {0.0, 1e-14, 1e-10, 3e-9, 1e-8, 2e-8, 1e-6, 1e-4, 0.01, 0.3, 1.0, 2.0, 3.0,
                       kPi - 1e-3, kPi - 1e-6, kPi - 1e-9}) {
    for (int k = 0; k < 3; ++k) out.push_back(angle * randomUnit(rng));
  }
  return out;
}

TEST(So3Hat, IsTheCrossProductMatrix) {
  const Eigen::Vector3d v(0.3, -1.2, 2.5);
  const Eigen::Vector3d w(-0.7, 0.4, 1.1);
  const Eigen::Matrix3d V = so3::hat(v);
  EXPECT_LT((V * w - v.cross(w)).norm(), 1e-15);
  EXPECT_EQ((V + V.transpose()).norm(), 0.0);
  // Entries by their definition.
  EXPECT_EQ(V(0, 1), -v.z());
  EXPECT_EQ(V(0, 2), v.y());
  EXPECT_EQ(V(1, 2), -v.x());
}

TEST(So3Exp, MatchesRodriguesWithTheFullAngle) {
  for (const Eigen::Vector3d& theta : sampleRotationVectors()) {
    const Eigen::Quaterniond q = so3::exp(theta);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_GE(q.w(), 0.0);
    EXPECT_LT((q.toRotationMatrix() - rodrigues(theta)).norm(), 1e-14) << theta.transpose();
  }
}

TEST(So3Exp, RotatesAboutTheAxisByTheAngle) {
  // A quarter turn about z maps x to y: the angle is the full angle, not half.
  const Eigen::Quaterniond q = so3::exp(Eigen::Vector3d(0.0, 0.0, kPi / 2.0));
  EXPECT_LT((q * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
}

TEST(So3Log, InvertsExpIncludingTinyAndNearPiAngles) {
  for (const Eigen::Vector3d& theta : sampleRotationVectors()) {
    const Eigen::Vector3d back = so3::log(so3::exp(theta));
    // Relative accuracy for tiny angles, absolute near π.
    EXPECT_LT((back - theta).norm(), 1e-15 + 1e-12 * theta.norm()) << theta.transpose();
  }
}

TEST(So3Log, IgnoresTheQuaternionSign) {
  for (const Eigen::Vector3d& theta : sampleRotationVectors()) {
    Eigen::Quaterniond q = so3::exp(theta);
    q.coeffs() = -q.coeffs();  // w < 0, the same rotation
    EXPECT_LT((so3::log(q) - theta).norm(), 1e-15 + 1e-12 * theta.norm()) << theta.transpose();
  }
}

TEST(So3Log, WrapsAnglesBeyondPi) {
  std::mt19937 rng(7);
  for (double angle : {kPi + 1e-6, kPi + 0.1, 4.0, 2.0 * kPi - 0.2}) {
    const Eigen::Vector3d axis = randomUnit(rng);
    const Eigen::Vector3d back = so3::log(so3::exp(angle * axis));
    // The same rotation with the angle in [0, π]: (angle − 2π) about the same axis.
    EXPECT_LT((back - (angle - 2.0 * kPi) * axis).norm(), 1e-12) << angle;
    EXPECT_LE(back.norm(), kPi + 1e-12);
  }
}

TEST(So3Log, MatchesRodriguesOfAMatrix) {
  // log of a rotation given as a matrix (through Eigen's matrix→quaternion conversion).
  const Eigen::Vector3d theta(0.4, -2.1, 1.3);
  const Eigen::Quaterniond q(rodrigues(theta));
  EXPECT_LT((so3::log(q) - theta).norm(), 1e-14);
}

// Central differences of θ ↦ Exp(θ), mapped to a right / left tangent vector.
Eigen::Matrix3d numericRightJacobian(const Eigen::Vector3d& theta) {
  const double h = 1e-6;
  Eigen::Matrix3d J;
  const Eigen::Quaterniond q_inv = so3::exp(theta).conjugate();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d step = h * Eigen::Vector3d::Unit(i);
    const Eigen::Vector3d plus = so3::log(q_inv * so3::exp(theta + step));
    const Eigen::Vector3d minus = so3::log(q_inv * so3::exp(theta - step));
    J.col(i) = (plus - minus) / (2.0 * h);
  }
  return J;
}

Eigen::Matrix3d numericLeftJacobian(const Eigen::Vector3d& theta) {
  const double h = 1e-6;
  Eigen::Matrix3d J;
  const Eigen::Quaterniond q_inv = so3::exp(theta).conjugate();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d step = h * Eigen::Vector3d::Unit(i);
    const Eigen::Vector3d plus = so3::log(so3::exp(theta + step) * q_inv);
    const Eigen::Vector3d minus = so3::log(so3::exp(theta - step) * q_inv);
    J.col(i) = (plus - minus) / (2.0 * h);
  }
  return J;
}

TEST(So3Jacobians, RightAndLeftMatchCentralDifferencesOfExp) {
  std::mt19937 rng(3);
  for (double angle : {0.0, 1e-7, 1e-3, 0.5, 1.5, 2.5, 3.0}) {
    const Eigen::Vector3d theta = angle * randomUnit(rng);
    EXPECT_LT((so3::rightJacobian(theta) - numericRightJacobian(theta)).norm(), 1e-8) << angle;
    EXPECT_LT((so3::leftJacobian(theta) - numericLeftJacobian(theta)).norm(), 1e-8) << angle;
  }
}

TEST(So3Jacobians, InversesAreInverses) {
  std::mt19937 rng(5);
  for (double angle : {0.0, 1e-9, 1e-7, 2e-6, 1e-3, 0.5, 1.5, 2.5, 3.0, kPi - 1e-4}) {
    const Eigen::Vector3d theta = angle * randomUnit(rng);
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    EXPECT_LT((so3::rightJacobian(theta) * so3::rightJacobianInverse(theta) - I).norm(), 1e-12)
        << angle;
    EXPECT_LT((so3::leftJacobian(theta) * so3::leftJacobianInverse(theta) - I).norm(), 1e-12)
        << angle;
  }
}

TEST(So3Jacobians, RightInverseMatchesCentralDifferencesOfLog) {
  // Log(Exp(θ) Exp(δ)) ≈ θ + Jr⁻¹(θ) δ.
  std::mt19937 rng(9);
  const double h = 1e-6;
  for (double angle : {0.0, 0.7, 2.0, 3.0}) {
    const Eigen::Vector3d theta = angle * randomUnit(rng);
    Eigen::Matrix3d numeric;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d step = h * Eigen::Vector3d::Unit(i);
      numeric.col(i) = (so3::log(so3::exp(theta) * so3::exp(step)) -
                        so3::log(so3::exp(theta) * so3::exp(-step))) /
                       (2.0 * h);
    }
    EXPECT_LT((so3::rightJacobianInverse(theta) - numeric).norm(), 1e-8) << angle;
  }
}

// Jr(θ) = I − (1 − cos a)/a² W + (a − sin a)/a³ W² evaluated with its Taylor series in long
// double: the reference for small angles, where the closed form loses digits.
Eigen::Matrix3d rightJacobianSeries(const Eigen::Vector3d& theta) {
  const long double a2 = static_cast<long double>(theta.squaredNorm());
  // (1 − cos a)/a² = 1/2 − a²/24 + a⁴/720;  (a − sin a)/a³ = 1/6 − a²/120 + a⁴/5040.
  const long double c1 = 0.5L - a2 / 24.0L + a2 * a2 / 720.0L;
  const long double c2 = 1.0L / 6.0L - a2 / 120.0L + a2 * a2 / 5040.0L;
  Eigen::Matrix3d W;
  W << 0.0, -theta.z(), theta.y(), theta.z(), 0.0, -theta.x(), -theta.y(), theta.x(), 0.0;
  return Eigen::Matrix3d::Identity() - static_cast<double>(c1) * W +
         static_cast<double>(c2) * W * W;
}

TEST(So3Jacobians, RightJacobianKeepsItsDigitsAtSmallAngles) {
  std::mt19937 rng(11);
  for (double angle : {5e-7, 1e-6, 1.5e-6, 3e-6, 1e-5, 1e-4, 1e-3}) {
    const Eigen::Vector3d theta = angle * randomUnit(rng);
    EXPECT_LT((so3::rightJacobian(theta) - rightJacobianSeries(theta)).norm(), 1e-15) << angle;
  }
}

TEST(So3Helpers, RotZAndYawPitchRoll) {
  const double yaw = 0.8;
  const double pitch = -0.3;
  const double roll = 1.1;
  const Eigen::Matrix3d R = rodrigues(Eigen::Vector3d(0.0, 0.0, yaw)) *
                            rodrigues(Eigen::Vector3d(0.0, pitch, 0.0)) *
                            rodrigues(Eigen::Vector3d(roll, 0.0, 0.0));
  EXPECT_LT((so3::rotZ(yaw) - rodrigues(Eigen::Vector3d(0.0, 0.0, yaw))).norm(), 1e-15);
  const Eigen::Vector3d ypr = so3::yawPitchRoll(R);
  EXPECT_NEAR(ypr.x(), yaw, 1e-14);
  EXPECT_NEAR(ypr.y(), pitch, 1e-14);
  EXPECT_NEAR(ypr.z(), roll, 1e-14);
}

}  // namespace
}  // namespace vilog
