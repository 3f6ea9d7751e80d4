// LidarPlaneFactor (eq. 11–13): zero residual at the truth of a synthetic scene whose keyframe
// poses move with constant rate and velocity (with δt = δt₀ and δt ≠ δt₀), analytic Jacobians
// against central differences on every block's manifold (the kit's GradientChecker and an
// explicit per-block check, dt and speed_bias included), bad input refused, and the Exp form of
// the time-offset compensation against the first-order one at 280°/s × 28 ms.
#include "lidar_factor.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include "state/state_registry.h"
#include "vilog/conformance/factor_checks.h"
#include "vilog/manifold.h"
#include "vilog/pose.h"
#include "vilog/so3.h"
#include "vilog/state_names.h"

namespace vilog::lidar {
namespace {

using conformance::FactorCheckOptions;
using conformance::Outcome;
using conformance::Report;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kDeg = M_PI / 180.0;
const std::string kExtrinsic = state_names::extrinsic("lidar0");
const std::string kDt = state_names::timeOffset("lidar0");

// A keyframe's true motion near its nav-state time τ: T_w_b(τ + s) = (p + v s, R Exp(ω s)),
// the motion the factor's compensation assumes (constant rate and velocity).
struct KeyframeTruth {
  Vector3d p_w_b;
  Quaterniond q_w_b;
  Vector3d v_w;
  Vector3d omega_b;  // ω_meas − b_g
  Vector3d bias_accel;
  Vector3d bias_gyro;
  double dt0;  // the offset it was requested with

  Pose bodyAt(double s) const {
    return Pose(p_w_b + v_w * s, (q_w_b * so3::exp(omega_b * s)).normalized());
  }
};

Pose lidarMountTruth() {
  // mav's T_b_l (configs/sim/mav.yaml): the LiDAR upside down, a few cm off the IMU.
  Matrix3d R;
  R << 0.99993817, -0.00770257, -0.00802099, -0.0077132, -0.99996941, -0.00129509, -0.00801077,
      0.00135687, -0.99996699;
  return Pose(Vector3d(0.042, -0.018, -0.063), Quaterniond(R).normalized());
}

class LidarFactorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ki_ = KeyframeTruth{Vector3d(3.0, -1.0, 4.0),
                        Quaterniond(Eigen::AngleAxisd(0.6, Vector3d(0.1, 0.2, 1.0).normalized())),
                        Vector3d(2.5, 1.0, -0.3),
                        Vector3d(0.3, -0.2, 4.2),  // ~240°/s yaw
                        Vector3d(0.05, -0.02, 0.01),
                        Vector3d(0.002, -0.001, 0.003),
                        -0.013};
    kj_ = KeyframeTruth{Vector3d(2.7, -1.2, 4.1),
                        Quaterniond(Eigen::AngleAxisd(0.35, Vector3d(0.0, 0.3, 1.0).normalized())),
                        Vector3d(2.2, 1.4, 0.2),
                        Vector3d(-0.2, 0.4, 3.5),
                        Vector3d(-0.03, 0.01, 0.02),
                        Vector3d(-0.001, 0.002, 0.001),
                        -0.020};
    T_b_l_ = lidarMountTruth();
  }

  // The registry at the truth for offset `dt` (the sweeps start at t_stamp + dt).
  void fillRegistry(double dt) {
    dt_true_ = dt;
    for (const auto& [k, truth] : {std::pair<KeyframeId, const KeyframeTruth*>{kI, &ki_}, {kJ, &kj_}}) {
      double pose[7];
      Pose(truth->p_w_b, truth->q_w_b).toArray(pose);
      registry_.create(state_names::navPose(k), ManifoldKind::kPose, 0, pose, "kernel", k);
      Eigen::Matrix<double, 9, 1> sb;
      sb << truth->v_w, truth->bias_accel, truth->bias_gyro;
      registry_.create(state_names::navSpeedBias(k), ManifoldKind::kEuclidean, 9, sb.data(), "kernel", k);
    }
    double ext[7];
    T_b_l_.toArray(ext);
    registry_.create(kExtrinsic, ManifoldKind::kPose, 0, ext, "lidar0");
    registry_.create(kDt, ManifoldKind::kEuclidean, 1, &dt, "lidar0");
  }

  // The LiDAR frame at each keyframe's sweep start, in w (the truth the factor must reproduce).
  Pose lidarAtSweepStart(const KeyframeTruth& k) const { return k.bodyAt(dt_true_ - k.dt0) * T_b_l_; }

  // A correspondence at the truth: the world point X seen from l_i, on a plane through X with
  // normal n_w, expressed in l_j.
  LidarPlaneFactor::Correspondence correspondence(const Vector3d& X_w, const Vector3d& n_w,
                                                  double sigma_m = 0.02) const {
    const Pose T_w_li = lidarAtSweepStart(ki_);
    const Pose T_w_lj = lidarAtSweepStart(kj_);
    LidarPlaneFactor::Correspondence c;
    c.i = kI;
    c.j = kJ;
    c.p_li = T_w_li.inverse() * X_w;
    c.n_lj = T_w_lj.q.inverse() * n_w.normalized();
    c.d_lj = -c.n_lj.dot(T_w_lj.inverse() * X_w);
    c.weight = 1.0 / sigma_m;
    c.omega_meas_i = ki_.omega_b + ki_.bias_gyro;
    c.omega_meas_j = kj_.omega_b + kj_.bias_gyro;
    c.dt0_i = ki_.dt0;
    c.dt0_j = kj_.dt0;
    return c;
  }

  LidarPlaneFactor::Calibration estimatedCalibration() const {
    LidarPlaneFactor::Calibration calib;
    calib.extrinsic_block = kExtrinsic;
    calib.dt_block = kDt;
    calib.T_b_l = Pose();  // not used: estimated
    return calib;
  }

  std::vector<const double*> parametersOf(const Factor& f) const {
    std::vector<const double*> p;
    for (const auto& name : f.blocks()) p.push_back(registry_.find(name));
    return p;
  }

  double residual(const Factor& f) const {
    double e = 0.0;
    EXPECT_TRUE(f.evaluate(parametersOf(f).data(), &e, nullptr));
    return e;
  }

  static constexpr KeyframeId kI = 7;
  static constexpr KeyframeId kJ = 6;
  KeyframeTruth ki_, kj_;
  Pose T_b_l_;
  double dt_true_ = 0.0;
  kernel::StateRegistryImpl registry_;
};

// A handful of points on planes of different orientation, 3-25 m away.
std::vector<std::pair<Vector3d, Vector3d>> scenePoints() {
  return {{Vector3d(15.0, 4.0, 1.0), Vector3d(-1.0, 0.1, 0.0)},
          {Vector3d(4.0, -12.0, 6.0), Vector3d(0.2, 1.0, 0.1)},
          {Vector3d(6.0, 2.0, 0.0), Vector3d(0.0, 0.0, 1.0)},
          {Vector3d(-20.0, 9.0, 3.0), Vector3d(0.7, -0.5, 0.3)},
          {Vector3d(2.0, 1.0, 8.0), Vector3d(0.1, 0.2, -1.0)}};
}

TEST_F(LidarFactorTest, ZeroResidualAtTruthWithTheOffsetWhereRequested) {
  fillRegistry(-0.013);  // = δt₀ of keyframe i, not of j: Δ_i = 0, Δ_j = 7 ms
  for (const auto& [X, n] : scenePoints()) {
    LidarPlaneFactor factor(correspondence(X, n), estimatedCalibration());
    EXPECT_LT(std::fabs(residual(factor)), 1e-9);
  }
  // Both keyframes requested at the true offset: Δ = 0 for both, the speed_bias blocks stay in
  // (dt is estimated) and the residual is zero.
  kj_.dt0 = -0.013;
  LidarPlaneFactor factor(correspondence(scenePoints()[0].first, scenePoints()[0].second),
                          estimatedCalibration());
  EXPECT_TRUE(factor.touchesSpeedBias());
  EXPECT_LT(std::fabs(residual(factor)), 1e-9);
}

TEST_F(LidarFactorTest, ZeroResidualAtTruthAndJacobiansOnEveryManifold) {
  fillRegistry(-0.008);  // Δ_i = 5 ms, Δ_j = 12 ms
  for (const auto& [X, n] : scenePoints()) {
    LidarPlaneFactor factor(correspondence(X, n), estimatedCalibration());
    ASSERT_EQ(factor.blocks().size(), 6u);
    EXPECT_EQ(factor.blocks()[0], "nav/7/pose");
    EXPECT_EQ(factor.blocks()[1], "nav/6/pose");
    EXPECT_EQ(factor.blocks()[2], "nav/7/speed_bias");
    EXPECT_EQ(factor.blocks()[3], "nav/6/speed_bias");
    EXPECT_EQ(factor.blocks()[4], kExtrinsic);
    EXPECT_EQ(factor.blocks()[5], kDt);
    EXPECT_EQ(factor.modality(), 'L');
    EXPECT_EQ(factor.keyframe(), kI);
    FactorCheckOptions options;
    options.expected_residual_dim = 1;
    options.name_prefix = "lidar";
    options.zero_residual_tolerance = 1e-8;  // whitened: 1e-8 σ of 2 cm
    const Report report = conformance::checkFactor(factor, registry_, options);
    EXPECT_TRUE(report.allPassed()) << report.format();
    EXPECT_EQ(report.outcomeOf("lidar.zero_residual"), Outcome::kPass);
    EXPECT_EQ(report.outcomeOf("lidar.jacobians"), Outcome::kPass);
  }
}

// Central differences on each block's tangent space (Plus of its manifold), away from the truth
// (every block perturbed, so no term vanishes by luck), against the analytic Jacobian projected
// with PlusJacobian. Every block must have a non-zero Jacobian: the speed_bias (v and b_g) and dt
// columns carry the time-offset compensation.
TEST_F(LidarFactorTest, EveryBlockJacobianMatchesCentralDifferencesOffTruth) {
  fillRegistry(-0.008);
  LidarPlaneFactor factor(correspondence(Vector3d(12.0, -5.0, 2.0), Vector3d(-0.8, 0.5, 0.2)),
                          estimatedCalibration());
  // Move every block off the truth.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal;
  std::vector<std::unique_ptr<Manifold>> manifolds;
  for (const auto& name : factor.blocks()) {
    const BlockInfo* info = registry_.info(name);
    ASSERT_NE(info, nullptr);
    std::unique_ptr<Manifold> m;
    if (info->kind == ManifoldKind::kPose) m = std::make_unique<PoseManifold>();
    else m = std::make_unique<EuclideanManifold>(info->ambient_size);
    double* x = registry_.find(name);
    std::vector<double> delta(m->tangentSize()), moved(m->ambientSize());
    for (auto& d : delta) d = 0.02 * normal(rng);
    if (name == kDt) delta[0] = 0.004;
    m->plus(x, delta.data(), moved.data());
    std::copy(moved.begin(), moved.end(), x);
    manifolds.push_back(std::move(m));
  }
  const auto params = parametersOf(factor);
  std::vector<std::vector<double>> J(params.size());
  std::vector<double*> J_ptr;
  for (size_t b = 0; b < params.size(); ++b) {
    J[b].resize(manifolds[b]->ambientSize());
    J_ptr.push_back(J[b].data());
  }
  double e0 = 0.0;
  ASSERT_TRUE(factor.evaluate(params.data(), &e0, J_ptr.data()));
  EXPECT_GT(std::fabs(e0), 1.0) << "off the truth: a non-zero residual";
  for (size_t b = 0; b < params.size(); ++b) {
    SCOPED_TRACE(factor.blocks()[b]);
    const Manifold& m = *manifolds[b];
    const int amb = m.ambientSize(), tan = m.tangentSize();
    std::vector<double> plus_jac(amb * tan);
    m.plusJacobian(params[b], plus_jac.data());
    double largest = 0.0;
    for (int k = 0; k < tan; ++k) {
      double analytic = 0.0;
      for (int a = 0; a < amb; ++a) analytic += J[b][a] * plus_jac[a * tan + k];
      const double h = 1e-6;
      std::vector<double> delta(tan, 0.0), xp(amb), xm(amb);
      delta[k] = h;
      m.plus(params[b], delta.data(), xp.data());
      delta[k] = -h;
      m.plus(params[b], delta.data(), xm.data());
      auto with = [&](const std::vector<double>& x) {
        auto p = params;
        p[b] = x.data();
        double e = 0.0;
        EXPECT_TRUE(factor.evaluate(p.data(), &e, nullptr));
        return e;
      };
      const double numeric = (with(xp) - with(xm)) / (2 * h);
      EXPECT_NEAR(analytic, numeric, 1e-6 * std::max(1.0, std::fabs(numeric))) << "tangent " << k;
      largest = std::max(largest, std::fabs(analytic));
    }
    EXPECT_GT(largest, 1e-3) << "every block enters the residual";
  }
}

TEST_F(LidarFactorTest, FixedCalibrationDropsItsBlocks) {
  fillRegistry(-0.013);
  kj_.dt0 = -0.013;
  LidarPlaneFactor::Calibration fixed;
  fixed.T_b_l = T_b_l_;
  fixed.dt_s = -0.013;  // = both δt₀: nothing to compensate, no speed_bias either
  LidarPlaneFactor factor(correspondence(Vector3d(15.0, 4.0, 1.0), Vector3d(-1.0, 0.1, 0.0)), fixed);
  ASSERT_EQ(factor.blocks().size(), 2u);
  EXPECT_FALSE(factor.touchesSpeedBias());
  FactorCheckOptions options;
  options.expected_residual_dim = 1;
  const Report report = conformance::checkFactor(factor, registry_, options);
  EXPECT_TRUE(report.allPassed()) << report.format();
  // A fixed offset other than δt₀ still moves the poses: speed_bias stays, dt does not.
  fixed.dt_s = -0.008;
  LidarPlaneFactor moving(correspondence(Vector3d(15.0, 4.0, 1.0), Vector3d(-1.0, 0.1, 0.0)), fixed);
  ASSERT_EQ(moving.blocks().size(), 4u);
  EXPECT_TRUE(moving.touchesSpeedBias());
}

TEST_F(LidarFactorTest, BadInputIsRefusedNamingTheKeyframes) {
  fillRegistry(-0.008);
  auto c = correspondence(Vector3d(15.0, 4.0, 1.0), Vector3d(-1.0, 0.1, 0.0));
  auto expectRefused = [&](const LidarPlaneFactor::Correspondence& bad) {
    try {
      LidarPlaneFactor f(bad, estimatedCalibration());
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("keyframe 7 against keyframe 6"), std::string::npos) << e.what();
    }
  };
  auto bad = c;
  bad.p_li.x() = std::nan("");
  expectRefused(bad);
  bad = c;
  bad.n_lj.setZero();
  expectRefused(bad);
  bad = c;
  bad.weight = 0.0;
  expectRefused(bad);
  bad = c;
  bad.dt0_j = INFINITY;
  expectRefused(bad);
  // A non-finite state gives no residual.
  LidarPlaneFactor factor(c, estimatedCalibration());
  registry_.find(kDt)[0] = std::nan("");
  double e = 0.0;
  EXPECT_FALSE(factor.evaluate(parametersOf(factor).data(), &e, nullptr));
}

// On `mav` the yaw rate reaches 280°/s and the offsets to find are up to 28 ms: θ = 0.137 rad.
// The factor moves the keyframe pose by Exp(θ); the first-order I + [θ]× maps a point off by
// about θ²/2 of its range (0.54°: 19 cm at 20 m). At the truth the factor's residual vanishes,
// a first-order compensation's does not.
TEST_F(LidarFactorTest, ExpCompensationMattersAt280DegPerSecondOver28ms) {
  ki_.omega_b = Vector3d(0.0, 0.0, 280.0 * kDeg);
  ki_.v_w.setZero();
  ki_.dt0 = 0.0;
  kj_.omega_b.setZero();
  kj_.v_w.setZero();
  kj_.dt0 = -0.028;
  fillRegistry(-0.028);  // Δ_i = −28 ms, Δ_j = 0
  const Vector3d theta = ki_.omega_b * (dt_true_ - ki_.dt0);
  EXPECT_NEAR(theta.norm(), 0.137, 0.001);
  // A point 20 m from the body, across the rotation axis, on a plane facing it.
  const Pose T_w_bi = ki_.bodyAt(dt_true_ - ki_.dt0);
  const Vector3d dir_w = T_w_bi.q * Vector3d(1.0, 0.0, 0.0);
  const Vector3d X = T_w_bi.p + 20.0 * dir_w;
  const double sigma = 0.02;
  LidarPlaneFactor factor(correspondence(X, dir_w, sigma), estimatedCalibration());
  const double exact_m = residual(factor) * sigma;
  EXPECT_LT(std::fabs(exact_m), 1e-6);

  // The first-order compensation of the same keyframe pose, R_i (I + [θ]×), applied to the same
  // point: the mapped point lands off by ≈ θ²/2 · 20 m along the ray.
  const auto c = factor.correspondence();
  const Matrix3d R_i = ki_.q_w_b.toRotationMatrix();
  const Vector3d a = T_b_l_ * c.p_li;
  const Vector3d exact_w = R_i * so3::exp(theta).toRotationMatrix() * a;
  const Vector3d first_order_w = R_i * (Matrix3d::Identity() + so3::hat(theta)) * a;
  // Exp(θ) a = r (cos θ, sin θ), (I + [θ]×) a = r (1, θ): apart by ≈ r θ²/2, 0.54° of the range.
  const double total_error_rad = (first_order_w - exact_w).norm() / exact_w.norm();
  EXPECT_GT(total_error_rad, 0.45 * kDeg);
  EXPECT_LT(total_error_rad, 0.60 * kDeg);
  // Its point-to-plane distance at the truth: centimetres, against the factor's ~0.
  const Pose T_w_lj = lidarAtSweepStart(kj_);
  const Vector3d first_order_lj = T_w_lj.inverse() * (first_order_w + ki_.p_w_b);
  const double first_order_m = c.n_lj.dot(first_order_lj) + c.d_lj;
  EXPECT_GT(std::fabs(first_order_m), 0.15);
}

}  // namespace
}  // namespace vilog::lidar
