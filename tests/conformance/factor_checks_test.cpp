// checkFactor() on factors written here: a landmark seen from a pose, e = S (R_w_bᵀ (l_w − p_w_b)
// − z_b), once with automatic (ambient) Jacobians and once with analytic tangent Jacobians
// mapped to the ambient space through the pose manifold's PlusJacobian; and broken variants
// (a wrong Jacobian entry, an unwritten residual, a write beyond the residual) that must fail.
#include <limits>
#include <memory>

#include <Eigen/Dense>
#include <ceres/autodiff_cost_function.h>

#include <gtest/gtest.h>

#include "state/state_registry.h"
#include "vilog/conformance/factor_checks.h"
#include "vilog/factor.h"
#include "vilog/manifold.h"
#include "vilog/so3.h"

namespace vilog::conformance {
namespace {

constexpr double kSigma = 0.05;

struct LandmarkResidual {
  Eigen::Vector3d z_b;
  template <class T>
  bool operator()(const T* pose, const T* landmark, T* e) const {
    const Eigen::Matrix<T, 3, 1> p_w_b(pose[0], pose[1], pose[2]);
    const Eigen::Quaternion<T> q_w_b(pose[6], pose[3], pose[4], pose[5]);
    const Eigen::Matrix<T, 3, 1> l_w(landmark[0], landmark[1], landmark[2]);
    const Eigen::Matrix<T, 3, 1> l_b = q_w_b.conjugate() * (l_w - p_w_b);
    for (int i = 0; i < 3; ++i) e[i] = (l_b[i] - T(z_b[i])) / T(kSigma);
    return true;
  }
};

enum class Fault {
  kNone, kWrongJacobian, kUnwrittenResidual, kWritesBeyond, kWrongJacobianNormal, kNanResidual
};

// Automatic differentiation: Jacobians with respect to the ambient parameters.
class AutoLandmarkFactor final : public Factor {
 public:
  AutoLandmarkFactor(const Eigen::Vector3d& z_b, Fault fault)
      : Factor('T', 0, 3, {"nav/0/pose", "feat/l0"}), cost_(new LandmarkResidual{z_b}), fault_(fault) {}

  bool evaluate(const double* const* parameters, double* residuals, double** jacobians) const override {
    double e[3];
    if (!cost_.Evaluate(parameters, e, jacobians)) return false;
    const int written = fault_ == Fault::kUnwrittenResidual ? 2 : 3;
    for (int i = 0; i < written; ++i) residuals[i] = e[i];
    if (fault_ == Fault::kWritesBeyond) residuals[3] = 0.0;
    if (fault_ == Fault::kNanResidual) residuals[1] = std::numeric_limits<double>::quiet_NaN();
    if (fault_ == Fault::kWrongJacobian && jacobians != nullptr && jacobians[0] != nullptr) {
      jacobians[0][0 * 7 + 1] += 0.3;  // ∂e0/∂p_y: a tangent direction
    }
    return true;
  }

 private:
  ceres::AutoDiffCostFunction<LandmarkResidual, 3, 7, 3> cost_;
  Fault fault_;
};

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Analytic tangent Jacobians (δp, δθ with the left perturbation q' = Exp(δθ) ⊗ q), mapped to
// the ambient space with the pseudo-inverse of PlusJacobian: J_amb · PlusJacobian = J_tan,
// which differs from the true ambient derivative off the manifold (along q itself) — a
// checker comparing ambient Jacobians would refuse it, the tangent-space check must not.
class AnalyticLandmarkFactor final : public Factor {
 public:
  AnalyticLandmarkFactor(const Eigen::Vector3d& z_b, Fault fault)
      : Factor('T', 0, 3, {"nav/0/pose", "feat/l0"}), z_b_(z_b), fault_(fault) {}

  bool evaluate(const double* const* parameters, double* residuals, double** jacobians) const override {
    const Eigen::Vector3d p_w_b(parameters[0]);
    const Eigen::Quaterniond q_w_b(parameters[0][6], parameters[0][3], parameters[0][4], parameters[0][5]);
    const Eigen::Vector3d l_w(parameters[1]);
    const Eigen::Matrix3d R_b_w = q_w_b.normalized().toRotationMatrix().transpose();
    const Eigen::Vector3d d = l_w - p_w_b;
    Eigen::Map<Eigen::Vector3d> e(residuals);
    e = (R_b_w * d - z_b_) / kSigma;
    if (jacobians == nullptr) return true;
    if (jacobians[0] != nullptr) {
      Eigen::Matrix<double, 3, 6> J_tan;
      J_tan.leftCols<3>() = -R_b_w / kSigma;
      J_tan.rightCols<3>() = R_b_w * skew(d) / kSigma;
      if (fault_ == Fault::kWrongJacobianNormal) J_tan(1, 4) *= 1.5;
      Eigen::Matrix<double, 7, 6, Eigen::RowMajor> plus;
      PoseManifold().plusJacobian(parameters[0], plus.data());
      const Eigen::Matrix<double, 6, 7> pinv = (plus.transpose() * plus).inverse() * plus.transpose();
      Eigen::Map<Eigen::Matrix<double, 3, 7, Eigen::RowMajor>> J(jacobians[0]);
      J = J_tan * pinv;
    }
    if (jacobians[1] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> J(jacobians[1]);
      J = R_b_w / kSigma;
    }
    return true;
  }

 private:
  Eigen::Vector3d z_b_;
  Fault fault_;
};

class FactorChecksTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const Eigen::Quaterniond q_w_b =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()));
    const Eigen::Vector3d p_w_b(4.0, -2.0, 1.5);
    const Eigen::Vector3d l_w(10.0, 3.0, -1.0);
    double pose[7] = {p_w_b.x(), p_w_b.y(), p_w_b.z(), q_w_b.x(), q_w_b.y(), q_w_b.z(), q_w_b.w()};
    registry_.create("nav/0/pose", ManifoldKind::kPose, 0, pose, "kernel", 0);
    registry_.create("feat/l0", ManifoldKind::kEuclidean, 3, l_w.data(), "test");
    z_b_ = q_w_b.conjugate() * (l_w - p_w_b);  // the consistent measurement
  }

  kernel::StateRegistryImpl registry_;
  Eigen::Vector3d z_b_;
};

void expectAllPass(const Report& report) {
  EXPECT_TRUE(report.allPassed()) << report.format();
  EXPECT_EQ(report.count(Outcome::kPass), 7u) << report.format();
}

TEST_F(FactorChecksTest, CorrectAutodiffFactorPasses) {
  FactorCheckOptions options;
  options.expected_residual_dim = 3;
  expectAllPass(checkFactor(AutoLandmarkFactor(z_b_, Fault::kNone), registry_, options));
}

TEST_F(FactorChecksTest, CorrectTangentJacobiansPassInTheTangentSpace) {
  expectAllPass(checkFactor(AnalyticLandmarkFactor(z_b_, Fault::kNone), registry_));
}

TEST_F(FactorChecksTest, WrongJacobianFails) {
  const Report report = checkFactor(AutoLandmarkFactor(z_b_, Fault::kWrongJacobian), registry_);
  EXPECT_EQ(report.outcomeOf("factor.jacobians"), Outcome::kFail) << report.format();
  EXPECT_EQ(report.outcomeOf("factor.zero_residual"), Outcome::kPass);
  EXPECT_EQ(report.outcomeOf("factor.outputs_written"), Outcome::kPass);
}

TEST_F(FactorChecksTest, WrongRotationJacobianFails) {
  const Report report = checkFactor(AnalyticLandmarkFactor(z_b_, Fault::kWrongJacobianNormal), registry_);
  EXPECT_EQ(report.outcomeOf("factor.jacobians"), Outcome::kFail) << report.format();
}

TEST_F(FactorChecksTest, UnwrittenResidualEntryFails) {
  const Report report = checkFactor(AutoLandmarkFactor(z_b_, Fault::kUnwrittenResidual), registry_);
  const CheckResult* result = report.find("factor.outputs_written");
  ASSERT_NE(result, nullptr);
  EXPECT_EQ(result->outcome, Outcome::kFail) << report.format();
  EXPECT_NE(result->message.find("e[2]"), std::string::npos) << result->message;
}

TEST_F(FactorChecksTest, NanResidualFailsFiniteNotOutputsWritten) {
  // Written, but NaN: the entry is not left at the kit's poison, so only `finite` fails.
  const Report report = checkFactor(AutoLandmarkFactor(z_b_, Fault::kNanResidual), registry_);
  const CheckResult* finite = report.find("factor.finite");
  ASSERT_NE(finite, nullptr);
  EXPECT_EQ(finite->outcome, Outcome::kFail) << report.format();
  EXPECT_NE(finite->message.find("e[1]"), std::string::npos) << finite->message;
  EXPECT_EQ(report.outcomeOf("factor.outputs_written"), Outcome::kPass) << report.format();
  EXPECT_EQ(report.outcomeOf("factor.residual_dim"), Outcome::kPass);
}

TEST_F(FactorChecksTest, WriteBeyondTheResidualFails) {
  const Report report = checkFactor(AutoLandmarkFactor(z_b_, Fault::kWritesBeyond), registry_);
  EXPECT_EQ(report.outcomeOf("factor.residual_dim"), Outcome::kFail) << report.format();
}

TEST_F(FactorChecksTest, WrongDeclaredDimensionFails) {
  FactorCheckOptions options;
  options.expected_residual_dim = 2;
  const Report report = checkFactor(AutoLandmarkFactor(z_b_, Fault::kNone), registry_, options);
  EXPECT_EQ(report.outcomeOf("factor.residual_dim"), Outcome::kFail) << report.format();
}

TEST_F(FactorChecksTest, InconsistentPointFailsZeroResidual) {
  const Eigen::Vector3d wrong = z_b_ + Eigen::Vector3d(0.01, 0.0, 0.0);
  const Report report = checkFactor(AutoLandmarkFactor(wrong, Fault::kNone), registry_);
  EXPECT_EQ(report.outcomeOf("factor.zero_residual"), Outcome::kFail) << report.format();
  EXPECT_EQ(report.outcomeOf("factor.jacobians"), Outcome::kPass);

  FactorCheckOptions no_truth;
  no_truth.expect_zero_residual = false;
  no_truth.name_prefix = "landmark";
  const Report skipped = checkFactor(AutoLandmarkFactor(wrong, Fault::kNone), registry_, no_truth);
  EXPECT_EQ(skipped.outcomeOf("landmark.zero_residual"), Outcome::kSkip);
  EXPECT_TRUE(skipped.allPassed()) << skipped.format();
}

TEST_F(FactorChecksTest, UnknownBlockFails) {
  kernel::StateRegistryImpl empty;
  const Report report = checkFactor(AutoLandmarkFactor(z_b_, Fault::kNone), empty);
  EXPECT_EQ(report.outcomeOf("factor.blocks"), Outcome::kFail);
  EXPECT_EQ(report.outcomeOf("factor.jacobians"), Outcome::kSkip);
}

}  // namespace
}  // namespace vilog::conformance
