// ReprojectionFactor (eq. 6–8): zero residual at the truth of a synthetic scene whose
// observations move linearly in the image over the offsets (per-keyframe, shared and constant
// offsets), analytic Jacobians against central differences on every block's manifold (the kit's
// GradientChecker and an explicit per-block check off the truth, the δt terms included), the
// eq. 8 compensation on a moving camera, the offsets' random walk, and bad input refused.
#include "reprojection_factor.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include "offset_random_walk.h"
#include "state/state_registry.h"
#include "vilog/conformance/factor_checks.h"
#include "vilog/manifold.h"
#include "vilog/pose.h"
#include "vilog/so3.h"
#include "vilog/state_names.h"

namespace vilog::camera {
namespace {

using conformance::FactorCheckOptions;
using conformance::Outcome;
using conformance::Report;
using Eigen::Matrix2d;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector2d;
using Eigen::Vector3d;
using Offset = ReprojectionFactor::OffsetMode;

const std::string kCam = "cam0";
const std::string kExtrinsic = state_names::extrinsic(kCam);
const std::string kFeature = state_names::feature(kCam, 42);

Pose cameraMountTruth() {
  // urban's T_b_c (configs/sim/urban.yaml): the camera looking forward of a front-right-down IMU.
  Matrix3d R;
  R << 0.00549192, -0.00206914, 0.99998278, 0.99998051, -0.00295932, -0.00549803, 0.00297065,
      0.99999348, 0.00205284;
  return Pose(Vector3d(0.09, -0.2, -0.054), Quaterniond(R).normalized());
}

Vector2d project(const Pose& T_w_c, const Vector3d& p_w) {
  const Vector3d p_c = T_w_c.inverse() * p_w;
  return Vector2d(p_c.x() / p_c.z(), p_c.y() / p_c.z());
}

// A 2 × 2 whitening like the plugin's: the distortion Jacobian (focal ~1065 px) over σ = 0.7 px.
Matrix2d whitening() {
  Matrix2d J;
  J << 1010.0, 12.0, -7.0, 1032.0;
  return J / 0.7;
}

class ReprojectionFactorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // Front-right-down body, heading ~30° and ~45°, 1.1 m apart: the camera looks along b's x.
    const Matrix3d frd = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
    T_w_bi_ = Pose(Vector3d(3.0, -1.0, 0.4),
                   Quaterniond(Eigen::AngleAxisd(0.5, Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.035, Vector3d::UnitY()) * Quaterniond(frd)).normalized());
    T_w_bj_ = Pose(Vector3d(3.8, -0.3, 0.45),
                   Quaterniond(Eigen::AngleAxisd(0.75, Vector3d(0.05, -0.02, 1.0).normalized()) *
                               Quaterniond(frd)).normalized());
    T_b_c_ = cameraMountTruth();
  }

  // The world point seen by camera i at depth `depth` along its ray at normalised (x, y).
  Vector3d landmark(double x, double y, double depth) const {
    return (T_w_bi_ * T_b_c_) * (Vector3d(x, y, 1.0) * depth);
  }

  // Observations at the truth: each moves linearly in the image with its velocity over the
  // offset between its keyframe's time and the image's, so eq. 8 is exact.
  void observe(const Vector3d& p_w) {
    const Vector2d xy_i = project(T_w_bi_ * T_b_c_, p_w);
    const Vector2d xy_j = project(T_w_bj_ * T_b_c_, p_w);
    obs_i_.keyframe = kI;
    obs_i_.velocity = Vector2d(0.31, -0.12);
    obs_i_.dt0_s = dt0_i_;
    obs_i_.xy = xy_i + (dt_i_ - dt0_i_) * obs_i_.velocity;
    obs_j_.keyframe = kJ;
    obs_j_.velocity = Vector2d(-0.22, 0.4);
    obs_j_.dt0_s = dt0_j_;
    obs_j_.xy = xy_j + (dt_j_ - dt0_j_) * obs_j_.velocity;
    lambda_ = 1.0 / (T_w_bi_ * T_b_c_).inverse().operator*(p_w).z();
  }

  void fillRegistry() {
    double x[7];
    T_w_bi_.toArray(x);
    registry_.create(state_names::navPose(kI), ManifoldKind::kPose, 0, x, "kernel", kI);
    T_w_bj_.toArray(x);
    registry_.create(state_names::navPose(kJ), ManifoldKind::kPose, 0, x, "kernel", kJ);
    T_b_c_.toArray(x);
    registry_.create(kExtrinsic, ManifoldKind::kPose, 0, x, kCam);
    registry_.create(kFeature, ManifoldKind::kEuclidean, 1, &lambda_, kCam, kI);
    registry_.create(state_names::timeOffsetAt(kCam, kI), ManifoldKind::kEuclidean, 1, &dt_i_, kCam, kI);
    registry_.create(state_names::timeOffsetAt(kCam, kJ), ManifoldKind::kEuclidean, 1, &dt_j_, kCam, kJ);
    registry_.create(state_names::timeOffset(kCam), ManifoldKind::kEuclidean, 1, &dt_i_, kCam);
  }

  ReprojectionFactor::Calibration calibration(Offset mode) const {
    ReprojectionFactor::Calibration c;
    c.extrinsic_block = kExtrinsic;
    c.offset_mode = mode;
    if (mode == Offset::kShared) {
      c.dt_block_i = c.dt_block_j = state_names::timeOffset(kCam);
    } else if (mode == Offset::kPerKeyframe) {
      c.dt_block_i = state_names::timeOffsetAt(kCam, kI);
      c.dt_block_j = state_names::timeOffsetAt(kCam, kJ);
    }
    c.dt_s = dt_i_;
    return c;
  }

  std::vector<const double*> parametersOf(const Factor& f) const {
    std::vector<const double*> p;
    for (const auto& name : f.blocks()) p.push_back(registry_.find(name));
    return p;
  }

  Vector2d residual(const Factor& f) const {
    Vector2d e;
    EXPECT_TRUE(f.evaluate(parametersOf(f).data(), e.data(), nullptr));
    return e;
  }

  static constexpr KeyframeId kI = 4;
  static constexpr KeyframeId kJ = 9;
  Pose T_w_bi_, T_w_bj_, T_b_c_;
  double dt_i_ = 0.015, dt_j_ = 0.018;    // the true offsets of the two images
  double dt0_i_ = 0.0, dt0_j_ = 0.011;    // what their keyframes were requested with
  double lambda_ = 0.0;
  ReprojectionFactor::Observation obs_i_, obs_j_;
  kernel::StateRegistryImpl registry_;
};

std::vector<Vector3d> rayDepths() {  // (x, y, depth) in camera i: centre, corners, near and far
  return {{0.0, 0.0, 12.0}, {0.6, -0.4, 5.0}, {-0.55, 0.45, 30.0}, {0.2, 0.3, 2.0}, {-0.1, -0.5, 60.0}};
}

TEST_F(ReprojectionFactorTest, ZeroResidualAtTruthAndJacobiansWithPerKeyframeOffsets) {
  fillRegistry();
  for (const Vector3d& r : rayDepths()) {
    observe(landmark(r.x(), r.y(), r.z()));
    registry_.find(kFeature)[0] = lambda_;
    ReprojectionFactor factor(kFeature, obs_i_, obs_j_, whitening(), calibration(Offset::kPerKeyframe));
    ASSERT_EQ(factor.blocks().size(), 6u);
    EXPECT_EQ(factor.blocks()[0], "nav/4/pose");
    EXPECT_EQ(factor.blocks()[1], "nav/9/pose");
    EXPECT_EQ(factor.blocks()[2], kExtrinsic);
    EXPECT_EQ(factor.blocks()[3], kFeature);
    EXPECT_EQ(factor.blocks()[4], "calib/cam0/dt/4");
    EXPECT_EQ(factor.blocks()[5], "calib/cam0/dt/9");
    EXPECT_EQ(factor.modality(), 'V');
    EXPECT_EQ(factor.keyframe(), kJ) << "a reprojection factor belongs to its observing keyframe";
    FactorCheckOptions options;
    options.expected_residual_dim = 2;
    options.name_prefix = "camera";
    options.zero_residual_tolerance = 1e-8;  // whitened: σ of 0.7 px
    const Report report = conformance::checkFactor(factor, registry_, options);
    EXPECT_TRUE(report.allPassed()) << report.format();
    EXPECT_EQ(report.outcomeOf("camera.zero_residual"), Outcome::kPass);
    EXPECT_EQ(report.outcomeOf("camera.jacobians"), Outcome::kPass);
  }
}

TEST_F(ReprojectionFactorTest, SharedAndConstantOffsets) {
  dt_j_ = dt_i_;  // one offset for both images
  fillRegistry();
  observe(landmark(0.3, -0.2, 9.0));
  registry_.find(kFeature)[0] = lambda_;
  ReprojectionFactor shared(kFeature, obs_i_, obs_j_, whitening(), calibration(Offset::kShared));
  ASSERT_EQ(shared.blocks().size(), 5u);
  EXPECT_EQ(shared.blocks()[4], state_names::timeOffset(kCam));
  FactorCheckOptions options;
  options.expected_residual_dim = 2;
  Report report = conformance::checkFactor(shared, registry_, options);
  EXPECT_TRUE(report.allPassed()) << report.format();
  ReprojectionFactor constant(kFeature, obs_i_, obs_j_, whitening(), calibration(Offset::kConstant));
  ASSERT_EQ(constant.blocks().size(), 4u);
  report = conformance::checkFactor(constant, registry_, options);
  EXPECT_TRUE(report.allPassed()) << report.format();
  // The shared offset's Jacobian is the sum of the two per-keyframe ones.
  ReprojectionFactor split(kFeature, obs_i_, obs_j_, whitening(), calibration(Offset::kPerKeyframe));
  auto jacobianOf = [&](const Factor& f, std::size_t block) {
    std::vector<std::vector<double>> J;
    std::vector<double*> ptr;
    for (const auto& name : f.blocks()) J.emplace_back(2 * registry_.info(name)->ambient_size);
    for (auto& j : J) ptr.push_back(j.data());
    Vector2d e;
    EXPECT_TRUE(f.evaluate(parametersOf(f).data(), e.data(), ptr.data()));
    return Vector2d(J[block][0], J[block][1]);
  };
  const Vector2d sum = jacobianOf(split, 4) + jacobianOf(split, 5);
  EXPECT_LT((jacobianOf(shared, 4) - sum).norm(), 1e-9 * sum.norm());
  EXPECT_GT(jacobianOf(split, 4).norm(), 1e-3);
  EXPECT_GT(jacobianOf(split, 5).norm(), 1e-3);
}

// Central differences on each block's tangent space, away from the truth (every block moved),
// against the analytic Jacobian projected with PlusJacobian; every block enters the residual.
TEST_F(ReprojectionFactorTest, EveryBlockJacobianMatchesCentralDifferencesOffTruth) {
  fillRegistry();
  observe(landmark(0.4, 0.25, 7.0));
  registry_.find(kFeature)[0] = lambda_;
  ReprojectionFactor factor(kFeature, obs_i_, obs_j_, whitening(), calibration(Offset::kPerKeyframe));
  std::mt19937_64 rng(5);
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
    if (name == kFeature) delta[0] = 0.1 * lambda_;
    if (name.find("/dt/") != std::string::npos) delta[0] = 0.006;
    m->plus(x, delta.data(), moved.data());
    std::copy(moved.begin(), moved.end(), x);
    manifolds.push_back(std::move(m));
  }
  const auto params = parametersOf(factor);
  std::vector<std::vector<double>> J(params.size());
  std::vector<double*> J_ptr;
  for (size_t b = 0; b < params.size(); ++b) {
    J[b].resize(2 * manifolds[b]->ambientSize());
    J_ptr.push_back(J[b].data());
  }
  Vector2d e0;
  ASSERT_TRUE(factor.evaluate(params.data(), e0.data(), J_ptr.data()));
  EXPECT_GT(e0.norm(), 1.0) << "off the truth: a non-zero residual";
  for (size_t b = 0; b < params.size(); ++b) {
    SCOPED_TRACE(factor.blocks()[b]);
    const Manifold& m = *manifolds[b];
    const int amb = m.ambientSize(), tan = m.tangentSize();
    std::vector<double> plus_jac(amb * tan);
    m.plusJacobian(params[b], plus_jac.data());
    double largest = 0.0;
    for (int k = 0; k < tan; ++k) {
      const double h = 1e-7;
      std::vector<double> delta(tan, 0.0), xp(amb), xm(amb);
      delta[k] = h;
      m.plus(params[b], delta.data(), xp.data());
      delta[k] = -h;
      m.plus(params[b], delta.data(), xm.data());
      auto with = [&](const std::vector<double>& x) {
        auto p = params;
        p[b] = x.data();
        Vector2d e;
        EXPECT_TRUE(factor.evaluate(p.data(), e.data(), nullptr));
        return e;
      };
      const Vector2d numeric = (with(xp) - with(xm)) / (2 * h);
      for (int r = 0; r < 2; ++r) {
        double analytic = 0.0;
        for (int a = 0; a < amb; ++a) analytic += J[b][r * amb + a] * plus_jac[a * tan + k];
        EXPECT_NEAR(analytic, numeric[r], 1e-5 * std::max(1.0, std::fabs(numeric[r])))
            << "row " << r << " tangent " << k;
        largest = std::max(largest, std::fabs(analytic));
      }
    }
    EXPECT_GT(largest, 1e-2) << "every block enters the residual";
  }
}

// Eq. 8 on a moving camera: the body drives at 10 m/s and yaws at 30°/s; the images are taken
// Δ_i = 20 ms and Δ_j = 25 ms after their keyframes' times, the observations are the true
// projections then and their velocities the true image velocities. With the offsets at the
// truth the factor compensates to first order: what is left is second order in Δ (halving the
// offsets quarters it); told Δ = 0 it sees the whole first-order displacement (halving halves it).
TEST_F(ReprojectionFactorTest, PixelVelocityCompensatesTheOffsetToFirstOrder) {
  const Vector3d v_w(8.0, 6.0, 0.0);
  const Vector3d omega_b(0.0, 0.0, -30.0 * M_PI / 180.0);  // about b's z (down): a left turn
  auto bodyAt = [&](const Pose& T_w_b, double s) {
    return Pose(T_w_b.p + v_w * s, (T_w_b.q * so3::exp(omega_b * s)).normalized());
  };
  dt0_i_ = 0.0;
  dt0_j_ = 0.0;
  fillRegistry();
  const Vector3d p_w = landmark(0.5, 0.2, 8.0);  // 8 m ahead, off to the side
  auto observed = [&](const Pose& T_w_b, double delta, KeyframeId kf) {
    const double h = 1e-5;
    ReprojectionFactor::Observation o;
    o.keyframe = kf;
    o.dt0_s = 0.0;
    o.xy = project(bodyAt(T_w_b, delta) * T_b_c_, p_w);
    o.velocity = (project(bodyAt(T_w_b, delta + h) * T_b_c_, p_w) -
                  project(bodyAt(T_w_b, delta - h) * T_b_c_, p_w)) / (2 * h);
    return o;
  };
  registry_.find(kFeature)[0] = 1.0 / ((T_w_bi_ * T_b_c_).inverse() * p_w).z();
  // The residual norms with the offsets at the truth and at 0, for offsets scaled by `scale`.
  auto residuals = [&](double scale) {
    const double delta_i = 0.020 * scale, delta_j = 0.025 * scale;
    ReprojectionFactor factor(kFeature, observed(T_w_bi_, delta_i, kI), observed(T_w_bj_, delta_j, kJ),
                              whitening(), calibration(Offset::kPerKeyframe));
    registry_.find(state_names::timeOffsetAt(kCam, kI))[0] = delta_i;
    registry_.find(state_names::timeOffsetAt(kCam, kJ))[0] = delta_j;
    const double compensated = residual(factor).norm();
    registry_.find(state_names::timeOffsetAt(kCam, kI))[0] = 0.0;
    registry_.find(state_names::timeOffsetAt(kCam, kJ))[0] = 0.0;
    return std::make_pair(compensated, residual(factor).norm());
  };
  const auto [compensated, uncompensated] = residuals(1.0);
  const auto [compensated_half, uncompensated_half] = residuals(0.5);
  EXPECT_GT(uncompensated, 20.0) << "the offsets move the feature by many σ";
  EXPECT_LT(compensated, 0.2 * uncompensated);
  EXPECT_NEAR(uncompensated / uncompensated_half, 2.0, 0.2) << "first order";
  EXPECT_NEAR(compensated / compensated_half, 4.0, 0.4) << "second order";
}

TEST_F(ReprojectionFactorTest, BadInputIsRefusedNamingTheFeature) {
  fillRegistry();
  observe(landmark(0.1, 0.1, 10.0));
  auto expectRefused = [&](const ReprojectionFactor::Observation& i, const ReprojectionFactor::Observation& j,
                           const Matrix2d& S) {
    try {
      ReprojectionFactor f(kFeature, i, j, S, calibration(Offset::kPerKeyframe));
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(kFeature), std::string::npos) << e.what();
    }
  };
  auto bad = obs_i_;
  bad.xy.x() = std::nan("");
  expectRefused(bad, obs_j_, whitening());
  bad = obs_j_;
  bad.velocity.y() = INFINITY;
  expectRefused(obs_i_, bad, whitening());
  expectRefused(obs_i_, obs_j_, Matrix2d::Zero());
  expectRefused(obs_i_, obs_i_, whitening());  // a keyframe against itself
  // A non-finite or zero inverse depth gives no residual.
  ReprojectionFactor factor(kFeature, obs_i_, obs_j_, whitening(), calibration(Offset::kPerKeyframe));
  Vector2d e;
  registry_.find(kFeature)[0] = 0.0;
  EXPECT_FALSE(factor.evaluate(parametersOf(factor).data(), e.data(), nullptr));
  registry_.find(kFeature)[0] = std::nan("");
  EXPECT_FALSE(factor.evaluate(parametersOf(factor).data(), e.data(), nullptr));
}

TEST_F(ReprojectionFactorTest, OffsetRandomWalkIsWhitenedBySigmaSqrtInterval) {
  fillRegistry();  // dt/4 = 15 ms, dt/9 = 18 ms
  OffsetRandomWalk walk(state_names::timeOffsetAt(kCam, kI), state_names::timeOffsetAt(kCam, kJ),
                        1e-3, 0.25);
  EXPECT_EQ(walk.modality(), modality::kPrior);
  EXPECT_EQ(walk.keyframe(), kNoKeyframe);
  double e = 0.0;
  ASSERT_TRUE(walk.evaluate(parametersOf(walk).data(), &e, nullptr));
  EXPECT_NEAR(e, 0.003 / (1e-3 * 0.5), 1e-9);
  FactorCheckOptions options;
  options.expected_residual_dim = 1;
  options.expect_zero_residual = false;
  const Report report = conformance::checkFactor(walk, registry_, options);
  EXPECT_TRUE(report.allPassed()) << report.format();
  EXPECT_THROW(OffsetRandomWalk(kFeature, kFeature, 1e-3, 1.0), std::invalid_argument);
  EXPECT_THROW(OffsetRandomWalk("a", "b", 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(OffsetRandomWalk("a", "b", 1e-3, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace vilog::camera
