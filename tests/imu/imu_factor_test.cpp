// ImuFactor and ImuPriorFactor through the conformance kit's checkFactor (zero residual at a
// consistent point, analytic Jacobians against central differences on the manifolds), a
// deliberately wrong Jacobian that must fail, the residual at the analytic truth, and the
// whitening: D of consistent noisy factors averages χ²(15)'s mean.
#include <random>

#include <gtest/gtest.h>

#include "imu_factor.h"
#include "imu_test_util.h"
#include "nav_state_blocks.h"
#include "state/state_registry.h"
#include "vilog/conformance/factor_checks.h"
#include "vilog/state_names.h"

namespace vilog::imu {
namespace {

using conformance::checkFactor;
using conformance::FactorCheckOptions;
using conformance::Outcome;
using conformance::Report;
using testing::AnalyticTrajectory;
using testing::putState;
using testing::integrateAll;
using testing::readings;

// GradientChecker's central differences step relative to each parameter's magnitude: the
// biases (~1e-3) would get steps of ~1e-9, where round-off of the whitened residual (S ~ 1e4)
// dominates. 1e-4 keeps every step between 1e-7 (biases) and 5e-4 (positions).
constexpr double kRelativeStep = 1e-4;

ImuNoise eurocNoise() {
  ImuNoise n;
  n.gyroscope_noise_density = 1.6968e-4;
  n.accelerometer_noise_density = 2.0e-3;
  n.gyroscope_random_walk = 1.9393e-5;
  n.accelerometer_random_walk = 3.0e-3;
  return n;
}


// Every kit check but the Jacobians passed. At an exactly consistent point Ceres 2.1's
// GradientChecker (Ridders' extrapolation from a 1e-2 relative initial step, not settable
// through the kit) disagrees with plain central differences by up to 1e-3 relative on the
// rotation columns, and flags round-off-sized entries of structurally zero Jacobian entries;
// there the Jacobians are checked by tangentJacobianError() below, and by the kit at points
// away from consistency (JacobiansAgreeAwayFromTheConsistentPoint).
void expectAllButJacobiansPass(const Report& report) {
  for (const char* name : {"factor.blocks", "factor.residual_dim", "factor.outputs_written",
                           "factor.same_residual", "factor.zero_residual"}) {
    EXPECT_EQ(report.outcomeOf(name), Outcome::kPass) << name << "\n" << report.format();
  }
}

// Largest |J_analytic − J_numeric| / max(1, |J_numeric|) over every block, with J_analytic the
// factor's ambient Jacobian projected on the tangent space (· PlusJacobian) and J_numeric
// central differences of the residual along Plus(x, ±h e_k), h = 1e-6.
double tangentJacobianError(const Factor& factor, kernel::StateRegistryImpl& registry) {
  const auto& names = factor.blocks();
  const int dim = factor.residualDim();
  std::vector<const double*> params;
  for (const auto& n : names) params.push_back(registry.find(n));
  std::vector<std::vector<double>> jac(names.size());
  std::vector<double*> jp;
  for (std::size_t b = 0; b < names.size(); ++b) {
    jac[b].resize(dim * registry.info(names[b])->ambient_size);
    jp.push_back(jac[b].data());
  }
  std::vector<double> e0(dim);
  EXPECT_TRUE(factor.evaluate(params.data(), e0.data(), jp.data()));
  double worst = 0.0;
  for (std::size_t b = 0; b < names.size(); ++b) {
    const Manifold& m = registry.sdkManifold(names[b]);
    const int amb = m.ambientSize(), tan = m.tangentSize();
    Eigen::MatrixXd P(amb, tan);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Prow(amb, tan);
    m.plusJacobian(params[b], Prow.data());
    P = Prow;
    const Eigen::MatrixXd J = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                                                       Eigen::RowMajor>>(jac[b].data(), dim, amb) * P;
    for (int c = 0; c < tan; ++c) {
      const double h = 1e-6;
      std::vector<double> d(tan, 0.0), xp(amb), xm(amb), ep(dim), em(dim);
      d[c] = h;
      m.plus(params[b], d.data(), xp.data());
      d[c] = -h;
      m.plus(params[b], d.data(), xm.data());
      std::vector<const double*> pp = params;
      pp[b] = xp.data();
      factor.evaluate(pp.data(), ep.data(), nullptr);
      pp[b] = xm.data();
      factor.evaluate(pp.data(), em.data(), nullptr);
      for (int r = 0; r < dim; ++r) {
        const double num = (ep[r] - em[r]) / (2 * h);
        worst = std::max(worst, std::fabs(num - J(r, c)) / std::max(1.0, std::fabs(num)));
      }
    }
  }
  return worst;
}

class ImuFactorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    samples_ = readings(traj_, fromSeconds(1.0), fromSeconds(2.0), 5'000'000);
    pre_.emplace(integrateAll(samples_, eurocNoise(), ba_, bg_));
  }
  AnalyticTrajectory traj_;
  std::vector<ImuSample> samples_;
  const Eigen::Vector3d ba_{0.03, -0.02, 0.05};
  const Eigen::Vector3d bg_{0.001, 0.002, -0.0015};
  std::optional<Preintegration> pre_;
  kernel::StateRegistryImpl registry_;
};

TEST_F(ImuFactorTest, PassesTheKitAtAConsistentPoint) {
  // The readings are noise-free and bias-free; integrated at biases (ba, bg) they are
  // consistent with the state at j predicted from i carrying those biases.
  NavState i = traj_.nav(1.0, ba_, bg_);
  NavState j = pre_->predict(i);
  putState(registry_, 3, i);
  putState(registry_, 4, j);
  const ImuFactor factor(3, 4, *pre_);
  EXPECT_EQ(factor.modality(), 'I');
  EXPECT_EQ(factor.keyframe(), 4);
  FactorCheckOptions options;
  options.expected_residual_dim = 15;
  options.relative_step_size = kRelativeStep;
  const Report report = checkFactor(factor, registry_, options);
  expectAllButJacobiansPass(report);
  EXPECT_LT(tangentJacobianError(factor, registry_), 1e-5);
}

TEST_F(ImuFactorTest, ResidualAtTheAnalyticTruthIsSmall) {
  // Bias-free readings of the true motion, integrated at zero bias, against the true states:
  // only the 200 Hz discretisation remains, far below one σ.
  const Preintegration pre = integrateAll(samples_, eurocNoise(), Eigen::Vector3d::Zero(),
                                          Eigen::Vector3d::Zero());
  putState(registry_, 0, traj_.nav(1.0));
  putState(registry_, 1, traj_.nav(2.0));
  const ImuFactor factor(0, 1, pre);
  FactorCheckOptions options;
  options.zero_residual_tolerance = 0.05;  // σ
  options.relative_step_size = kRelativeStep;
  const Report report = checkFactor(factor, registry_, options);
  expectAllButJacobiansPass(report);
  EXPECT_LT(tangentJacobianError(factor, registry_), 1e-5);
}

TEST_F(ImuFactorTest, JacobiansAgreeAwayFromTheConsistentPoint) {
  // Every term active: biases away from the linearisation point (bias correction), a rotation
  // residual of a few degrees, velocity and position residuals.
  NavState i = traj_.nav(1.0, ba_ + Eigen::Vector3d(0.02, 0.01, -0.03),
                         bg_ + Eigen::Vector3d(-0.003, 0.002, 0.004));
  NavState j = traj_.nav(2.0, ba_ + Eigen::Vector3d(0.01, 0.0, 0.02), bg_);
  j.q_w_b = (so3::exp(Eigen::Vector3d(0.04, -0.05, 0.03)) * j.q_w_b).normalized();
  j.p_w_b += Eigen::Vector3d(0.3, -0.2, 0.1);
  j.v_w += Eigen::Vector3d(-0.1, 0.2, 0.05);
  putState(registry_, 0, i);
  putState(registry_, 1, j);
  FactorCheckOptions options;
  options.expect_zero_residual = false;
  options.jacobian_relative_precision = 1e-5;
  options.relative_step_size = kRelativeStep;
  const ImuFactor factor(0, 1, *pre_);
  const Report report = checkFactor(factor, registry_, options);
  EXPECT_TRUE(report.allPassed()) << report.format();
  EXPECT_EQ(report.outcomeOf("factor.jacobians"), Outcome::kPass) << report.format();
  EXPECT_LT(tangentJacobianError(factor, registry_), 1e-5);
}

// An ImuFactor whose Jacobian has one wrong tangent entry: ∂e/∂θ_i scaled.
class WrongJacobianFactor final : public Factor {
 public:
  explicit WrongJacobianFactor(const Preintegration& pre)
      : Factor('I', 1, 15, ImuFactor(0, 1, pre).blocks()), inner_(0, 1, pre) {}
  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override {
    if (!inner_.evaluate(parameters, residuals, jacobians)) return false;
    if (jacobians != nullptr && jacobians[1] != nullptr) {
      for (int r = 0; r < 15; ++r) jacobians[1][r * 9 + 7] *= 1.02;  // ∂e/∂b_g,y of i
    }
    return true;
  }

 private:
  ImuFactor inner_;
};

TEST_F(ImuFactorTest, AWrongJacobianFailsTheCheck) {
  // At the point where the correct factor passes the kit, the one with a 2 % error in one
  // column fails it.
  NavState i = traj_.nav(1.0, ba_ + Eigen::Vector3d(0.02, 0.01, -0.03),
                         bg_ + Eigen::Vector3d(-0.003, 0.002, 0.004));
  NavState j = traj_.nav(2.0, ba_, bg_);
  j.q_w_b = (so3::exp(Eigen::Vector3d(0.04, -0.05, 0.03)) * j.q_w_b).normalized();
  j.p_w_b += Eigen::Vector3d(0.3, -0.2, 0.1);
  putState(registry_, 0, i);
  putState(registry_, 1, j);
  FactorCheckOptions options;
  options.relative_step_size = kRelativeStep;
  options.expect_zero_residual = false;
  EXPECT_EQ(checkFactor(ImuFactor(0, 1, *pre_), registry_, options).outcomeOf("factor.jacobians"),
            Outcome::kPass);
  const Report report = checkFactor(WrongJacobianFactor(*pre_), registry_, options);
  EXPECT_EQ(report.outcomeOf("factor.jacobians"), Outcome::kFail) << report.format();
  EXPECT_EQ(report.outcomeOf("factor.same_residual"), Outcome::kPass) << report.format();
  EXPECT_GT(tangentJacobianError(WrongJacobianFactor(*pre_), registry_), 1e-3);
}

TEST_F(ImuFactorTest, AmbientJacobianIsTheTangentOneThroughMinusJacobian) {
  // MinusJacobian is the pseudo-inverse of PlusJacobian on unit quaternions: their product is I.
  const Eigen::Quaterniond q = traj_.nav(1.3).q_w_b;
  const double x[7] = {1, 2, 3, q.x(), q.y(), q.z(), q.w()};
  Eigen::Matrix<double, 7, 6, Eigen::RowMajor> plus;
  Eigen::Matrix<double, 6, 7, Eigen::RowMajor> minus;
  PoseManifold().plusJacobian(x, plus.data());
  PoseManifold().minusJacobian(x, minus.data());
  EXPECT_TRUE((minus * plus).isApprox(Eigen::Matrix<double, 6, 6>::Identity(), 1e-14));
  const Eigen::Matrix<double, 6, 7> pinv = (plus.transpose() * plus).inverse() * plus.transpose();
  EXPECT_TRUE(pinv.isApprox(Eigen::Matrix<double, 6, 7>(minus), 1e-12));
}

TEST_F(ImuFactorTest, WhitenedResidualOfNoisyFactorsIsChiSquare15) {
  // Readings with white noise (σ/√Δt per sample) and a bias random walk, at the EuRoC noise
  // densities; the factor at the TRUE states (true biases at i and j): D = ‖e‖² ~ χ²(15).
  const ImuNoise noise = eurocNoise();
  std::mt19937_64 rng(42);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto gauss = [&] { return Eigen::Vector3d(n01(rng), n01(rng), n01(rng)); };
  const double dt = 0.005;
  const int trials = 300;
  double sum_d = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    Eigen::Vector3d ba = 0.05 * gauss(), bg = 0.002 * gauss();
    const Eigen::Vector3d ba_i = ba, bg_i = bg;
    std::vector<ImuSample> noisy;
    for (int k = 0; k <= 200; ++k) {
      ImuSample s = traj_.reading(fromSeconds(1.0) + k * 5'000'000);
      s.gyro_b += bg + noise.gyroscope_noise_density / std::sqrt(dt) * gauss();
      s.accel_b += ba + noise.accelerometer_noise_density / std::sqrt(dt) * gauss();
      noisy.push_back(s);
      ba += noise.accelerometer_random_walk * std::sqrt(dt) * gauss();
      bg += noise.gyroscope_random_walk * std::sqrt(dt) * gauss();
    }
    const Preintegration pre = integrateAll(noisy, noise, ba_i, bg_i);
    kernel::StateRegistryImpl registry;
    putState(registry, 0, traj_.nav(1.0, ba_i, bg_i));
    putState(registry, 1, traj_.nav(2.0, ba, bg));
    const ImuFactor factor(0, 1, pre);
    const double* params[4] = {registry.find("nav/0/pose"), registry.find("nav/0/speed_bias"),
                               registry.find("nav/1/pose"), registry.find("nav/1/speed_bias")};
    Eigen::Matrix<double, 15, 1> e;
    ASSERT_TRUE(factor.evaluate(params, e.data(), nullptr));
    sum_d += e.squaredNorm();
  }
  const double mean_d = sum_d / trials;
  std::printf("mean D over %d trials: %.3f (chi2(15) mean 15, sd of the mean %.2f)\n", trials,
              mean_d, std::sqrt(30.0 / trials));
  // The mean of 300 χ²(15) draws has sd 0.32; allow model approximations (neglected
  // correlations between intervals) of about 10 %.
  EXPECT_GT(mean_d, 13.0);
  EXPECT_LT(mean_d, 17.0);
}

TEST_F(ImuFactorTest, RejectsAnEmptyInterval) {
  const Preintegration empty(eurocNoise(), ba_, bg_);
  EXPECT_THROW(ImuFactor(0, 1, empty), std::invalid_argument);
}

TEST(ImuPriorFactor, PassesTheKit) {
  const AnalyticTrajectory traj;
  const NavState mean = traj.nav(0.5, Eigen::Vector3d(0.01, 0.02, -0.01), Eigen::Vector3d(1e-3, 0, 2e-3));
  kernel::StateRegistryImpl registry;
  putState(registry, 0, mean);
  const ImuPriorFactor prior(0, mean, ImuPriorFactor::Sigmas{});
  EXPECT_EQ(prior.modality(), 'P');
  FactorCheckOptions options;
  options.expected_residual_dim = 15;
  Report report = checkFactor(prior, registry, options);
  expectAllButJacobiansPass(report);
  EXPECT_LT(tangentJacobianError(prior, registry), 1e-6);

  NavState away = mean;
  away.q_w_b = (so3::exp(Eigen::Vector3d(0.1, -0.2, 0.3)) * mean.q_w_b).normalized();
  away.p_w_b += Eigen::Vector3d(1, 2, 3);
  away.v_w += Eigen::Vector3d(0.1, 0, 0);
  putState(registry, 0, away);
  options.expect_zero_residual = false;
  report = checkFactor(prior, registry, options);
  EXPECT_TRUE(report.allPassed()) << report.format();
  EXPECT_LT(tangentJacobianError(prior, registry), 1e-6);
  // The yaw residual is in world z: 0.3 rad about z at σ_yaw.
  const double* params[2] = {registry.find("nav/0/pose"), registry.find("nav/0/speed_bias")};
  Eigen::Matrix<double, 15, 1> e;
  ASSERT_TRUE(prior.evaluate(params, e.data(), nullptr));
  EXPECT_NEAR(e[0], 1.0 / ImuPriorFactor::Sigmas{}.position_m, 1e-9);
  EXPECT_NEAR(e[5], 0.3 / ImuPriorFactor::Sigmas{}.yaw_rad, 1e-6);
  EXPECT_NEAR(e[3], 0.1 / ImuPriorFactor::Sigmas{}.roll_pitch_rad, 1e-6);
}

}  // namespace
}  // namespace vilog::imu
