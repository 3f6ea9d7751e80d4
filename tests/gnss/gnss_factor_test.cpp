// GnssFactor (eq. 14): zero residual at truth, declared dimension, Jacobians on the manifold
// through the conformance kit, a wrong Jacobian caught, the whitening giving χ²(3).
#include "gnss_factor.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <random>

#include "lever_arm_prior.h"
#include "state/state_registry.h"
#include "vilog/conformance/factor_checks.h"
#include "vilog/manifold.h"
#include "vilog/pose.h"
#include "vilog/so3.h"

namespace vilog::gnss {
namespace {

using conformance::FactorCheckOptions;
using conformance::Outcome;
using conformance::Report;

void expectAllPass(const Report& report) { EXPECT_TRUE(report.allPassed()) << report.format(); }

// An anisotropic, correlated covariance (m²).
Eigen::Matrix3d anisotropicCovariance() {
  Eigen::Matrix3d A;
  A << 0.05, 0.01, 0.0, 0.02, 0.03, 0.0, -0.01, 0.02, 0.12;
  return A * A.transpose() + 1e-4 * Eigen::Matrix3d::Identity();
}

class GnssFactorTest : public ::testing::Test {
 protected:
  GnssFactorTest() {
    T_w_b_ = Pose(
        Eigen::Vector3d(12.0, -4.0, 1.5),
        Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, -0.3, 0.9).normalized())));
    double x[7];
    T_w_b_.toArray(x);
    registry_.create("nav/3/pose", ManifoldKind::kPose, 0, x, "kernel", 3);
    registry_.create("calib/gnss0/lever_arm", ManifoldKind::kEuclidean, 3, lever_.data(), "gnss0");
    p_enu_ = T_w_b_.p + T_w_b_.q * lever_;
  }

  Eigen::Vector3d lever_{0.0, -0.07, -0.365};
  Pose T_w_b_;
  Eigen::Vector3d p_enu_;
  kernel::StateRegistryImpl registry_;
};

// Any S with SᵀS = Σ⁻¹ whitens: Q·S for an orthogonal Q too. The Cholesky S is triangular, so
// S·(−[R l]×) has structurally zero entries (e.g. row z, column δθ_z) which the projected
// ambient Jacobian reproduces only to rounding (1e-17) while Ceres' GradientChecker judges an
// entry that is not exactly 0 by its relative error; a full Q·S checks the same algebra with no
// structural zeros. The Cholesky S itself is checked below with an absolute tolerance.
Eigen::Matrix3d fullSquareRoot(const Eigen::Matrix3d& S) {
  const Eigen::Matrix3d Q =
      Eigen::AngleAxisd(0.9, Eigen::Vector3d(1.0, 2.0, -0.5).normalized()).toRotationMatrix();
  return Q * S;
}

TEST_F(GnssFactorTest, ZeroResidualAtTruthAndJacobiansOnTheManifold) {
  const auto S = GnssFactor::squareRootInformation(anisotropicCovariance());
  ASSERT_TRUE(S.has_value());
  GnssFactor factor(3, "nav/3/pose", p_enu_, fullSquareRoot(*S), lever_);
  EXPECT_EQ(factor.residualDim(), 3);
  EXPECT_EQ(factor.modality(), 'G');
  EXPECT_EQ(factor.keyframe(), 3);
  ASSERT_EQ(factor.blocks().size(), 1u);
  FactorCheckOptions options;
  options.expected_residual_dim = 3;
  options.name_prefix = "gnss";
  const Report report = conformance::checkFactor(factor, registry_, options);
  expectAllPass(report);
  EXPECT_EQ(report.outcomeOf("gnss.zero_residual"), Outcome::kPass);
  EXPECT_EQ(report.outcomeOf("gnss.jacobians"), Outcome::kPass);
}

TEST_F(GnssFactorTest, ResidualIsTheWhitenedLeverArmError) {
  const Eigen::Matrix3d cov = anisotropicCovariance();
  const auto S = GnssFactor::squareRootInformation(cov);
  ASSERT_TRUE(S.has_value());
  EXPECT_TRUE(((*S).transpose() * (*S) - cov.inverse()).cwiseAbs().maxCoeff() <
              1e-6 * cov.inverse().norm());
  const Eigen::Vector3d offset(0.3, -0.2, 0.5);
  GnssFactor factor(3, "nav/3/pose", p_enu_ + offset, *S, lever_);
  const double* params[] = {registry_.find("nav/3/pose")};
  Eigen::Vector3d e;
  ASSERT_TRUE(factor.evaluate(params, e.data(), nullptr));
  // D = rᵀ Σ⁻¹ r with r = −offset.
  EXPECT_NEAR(e.squaredNorm(), offset.dot(cov.inverse() * offset), 1e-9);
  // A factor without the lever arm (zero) is off by R·lever exactly.
  GnssFactor no_lever(3, "nav/3/pose", p_enu_, Eigen::Matrix3d::Identity(),
                      Eigen::Vector3d::Zero());
  ASSERT_TRUE(no_lever.evaluate(params, e.data(), nullptr));
  EXPECT_NEAR((e + T_w_b_.q * lever_).norm(), 0.0, 1e-12);
}

TEST_F(GnssFactorTest, EstimatedLeverArmBlock) {
  const auto S = GnssFactor::squareRootInformation(anisotropicCovariance());
  GnssFactor factor(3, "nav/3/pose", p_enu_, fullSquareRoot(*S), Eigen::Vector3d::Zero(),
                    std::string("calib/gnss0/lever_arm"));
  ASSERT_EQ(factor.blocks().size(), 2u);
  EXPECT_EQ(factor.blocks()[1], "calib/gnss0/lever_arm");
  FactorCheckOptions options;
  options.expected_residual_dim = 3;
  expectAllPass(conformance::checkFactor(factor, registry_, options));
  // The prior on it: zero at its prior value, Jacobians right.
  LeverArmPrior prior("calib/gnss0/lever_arm", lever_, 0.1);
  EXPECT_EQ(prior.modality(), 'P');
  expectAllPass(conformance::checkFactor(prior, registry_, options));
}

// The Cholesky-whitened factor against central differences on the pose manifold, with an
// absolute tolerance (see fullSquareRoot).
TEST_F(GnssFactorTest, CholeskyWhitenedJacobianByCentralDifferences) {
  const auto S = GnssFactor::squareRootInformation(anisotropicCovariance());
  ASSERT_TRUE(S.has_value());
  GnssFactor factor(3, "nav/3/pose", p_enu_ + Eigen::Vector3d(0.2, 0.1, -0.3), *S, lever_);
  const double* x = registry_.find("nav/3/pose");
  const double* params[] = {x};
  Eigen::Vector3d e;
  Eigen::Matrix<double, 3, 7, Eigen::RowMajor> J_ambient;
  double* jacobians[] = {J_ambient.data()};
  ASSERT_TRUE(factor.evaluate(params, e.data(), jacobians));
  Eigen::Matrix<double, 7, 6, Eigen::RowMajor> plus_jacobian;
  PoseManifold manifold;
  manifold.plusJacobian(x, plus_jacobian.data());
  const Eigen::Matrix<double, 3, 6> J_analytic = J_ambient * plus_jacobian;
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    double delta[6] = {0, 0, 0, 0, 0, 0};
    double xp[7], xm[7];
    delta[k] = h;
    manifold.plus(x, delta, xp);
    delta[k] = -h;
    manifold.plus(x, delta, xm);
    Eigen::Vector3d ep, em;
    const double* pp[] = {xp};
    const double* pm[] = {xm};
    ASSERT_TRUE(factor.evaluate(pp, ep.data(), nullptr));
    ASSERT_TRUE(factor.evaluate(pm, em.data(), nullptr));
    const Eigen::Vector3d numeric = (ep - em) / (2 * h);
    EXPECT_LT((J_analytic.col(k) - numeric).cwiseAbs().maxCoeff(), 1e-6) << "tangent column " << k;
  }
  // The analytic tangent Jacobian by hand: S [I, −[R l]×].
  Eigen::Matrix<double, 3, 6> J_expected;
  J_expected << *S, -(*S) * so3::hat(T_w_b_.q * lever_);
  EXPECT_LT((J_analytic - J_expected).cwiseAbs().maxCoeff(), 1e-12);
}

// The same residual with the sign of the rotation Jacobian flipped: the kit must fail it.
class WrongJacobianGnssFactor final : public Factor {
 public:
  WrongJacobianGnssFactor(const GnssFactor& inner)
      : Factor('G', inner.keyframe(), 3, inner.blocks()), inner_(inner) {}
  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override {
    if (!inner_.evaluate(parameters, residuals, jacobians)) return false;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      for (int r = 0; r < 3; ++r) {
        for (int c = 3; c < 7; ++c) jacobians[0][r * 7 + c] *= -1.0;
      }
    }
    return true;
  }

 private:
  const GnssFactor& inner_;
};

TEST_F(GnssFactorTest, WrongJacobianFailsTheKit) {
  GnssFactor factor(3, "nav/3/pose", p_enu_, Eigen::Matrix3d::Identity() * 10.0, lever_);
  WrongJacobianGnssFactor wrong(factor);
  const Report report = conformance::checkFactor(wrong, registry_);
  EXPECT_EQ(report.outcomeOf("factor.jacobians"), Outcome::kFail) << report.format();
  EXPECT_EQ(report.outcomeOf("factor.zero_residual"), Outcome::kPass);
}

// Fixes drawn from N(antenna, Σ): D = ‖e‖² averages 3 with variance 6 (χ²(3)).
TEST_F(GnssFactorTest, WhiteningGivesChiSquareThree) {
  const Eigen::Matrix3d cov = anisotropicCovariance();
  const auto S = GnssFactor::squareRootInformation(cov);
  ASSERT_TRUE(S.has_value());
  const Eigen::Matrix3d L = cov.llt().matrixL();
  std::mt19937_64 rng(42);
  std::normal_distribution<double> normal;
  const double* params[] = {registry_.find("nav/3/pose")};
  const int n = 4000;
  double sum = 0.0, sum_sq = 0.0;
  int above_99 = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d z(normal(rng), normal(rng), normal(rng));
    GnssFactor factor(3, "nav/3/pose", p_enu_ + L * z, *S, lever_);
    Eigen::Vector3d e;
    ASSERT_TRUE(factor.evaluate(params, e.data(), nullptr));
    const double D = e.squaredNorm();
    sum += D;
    sum_sq += D * D;
    if (D > 11.3449) ++above_99;  // χ²(0.99, 3)
  }
  const double mean = sum / n;
  const double var = sum_sq / n - mean * mean;
  EXPECT_NEAR(mean, 3.0, 0.15);
  EXPECT_NEAR(var, 6.0, 1.0);
  EXPECT_NEAR(static_cast<double>(above_99) / n, 0.01, 0.006);
}

TEST(GnssFactorCovariance, RejectsBadCovariances) {
  EXPECT_TRUE(GnssFactor::squareRootInformation(Eigen::Matrix3d::Identity() * 0.01).has_value());
  EXPECT_FALSE(GnssFactor::squareRootInformation(Eigen::Matrix3d::Zero()).has_value());
  Eigen::Matrix3d negative = Eigen::Matrix3d::Identity();
  negative(2, 2) = -0.1;
  EXPECT_FALSE(GnssFactor::squareRootInformation(negative).has_value());
  Eigen::Matrix3d singular = Eigen::Matrix3d::Identity();
  singular(2, 2) = 0.0;
  EXPECT_FALSE(GnssFactor::squareRootInformation(singular).has_value());
  Eigen::Matrix3d nan = Eigen::Matrix3d::Identity();
  nan(0, 1) = std::nan("");
  EXPECT_FALSE(GnssFactor::squareRootInformation(nan).has_value());
  Eigen::Matrix3d asymmetric = Eigen::Matrix3d::Identity();
  asymmetric(0, 1) = 0.5;
  EXPECT_FALSE(GnssFactor::squareRootInformation(asymmetric).has_value());
}

}  // namespace
}  // namespace vilog::gnss
