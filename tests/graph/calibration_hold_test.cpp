// Calibration observability (eq. 18) with holding, on synthetic windows whose answer is known:
// a GNSS-like antenna factor p + R·l observes a lever arm l only through rotation, so planar
// motion (rotation about one axis) leaves l's component along that axis unobservable — held,
// the rest estimated; 3-D rotation observes all of it; a prior alone observes nothing; and the
// navigation states' gauge drops out (Λ_θ is the same with the oldest pose held instead).
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <gtest/gtest.h>

#include "graph/calibration_observability.h"
#include "graph_test_util.h"
#include "vilog/so3.h"

namespace vilog::kernel::test {
namespace {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

const std::string kLever = "calib/gnss0/lever_arm";

Pose readPose(const double* x) { return Pose::fromArray(x); }

// e = (p + R·l − z) / σ on (pose, lever arm).
class AntennaFactor final : public NumericFactor {
 public:
  AntennaFactor(KeyframeId k, std::string pose, Vec3 z, double sigma)
      : NumericFactor('G', k, 3, {std::move(pose), kLever}, {7, 3}), z_(std::move(z)), sigma_(sigma) {}
  void residual(const std::vector<const double*>& x, Eigen::VectorXd& e) const override {
    const Pose T = readPose(x[0]);
    e = (T.p + T.q.normalized() * Eigen::Map<const Vec3>(x[1]) - z_) / sigma_;
  }

 private:
  Vec3 z_;
  double sigma_;
};

// The relative pose between two keyframes, as an odometry (modality I): only relative.
class RelativePoseFactor final : public NumericFactor {
 public:
  RelativePoseFactor(KeyframeId k, std::string a, std::string b, const Pose& T_a_b)
      : NumericFactor('I', k, 6, {std::move(a), std::move(b)}, {7, 7}), T_a_b_(T_a_b) {}
  void residual(const std::vector<const double*>& x, Eigen::VectorXd& e) const override {
    const Pose A = readPose(x[0]);
    const Pose B = readPose(x[1]);
    const Pose T = A.inverse() * B;
    e.head<3>() = (T.p - T_a_b_.p) / 0.01;
    e.tail<3>() = so3::log(T.q.normalized() * T_a_b_.q.conjugate()) / 0.001;
  }

 private:
  Pose T_a_b_;
};

// e = (l − l0) / σ: the initial guess's prior (modality P).
class LeverPrior final : public Factor {
 public:
  LeverPrior(Vec3 l0, double sigma) : Factor('P', kNoKeyframe, 3, {kLever}), l0_(l0), sigma_(sigma) {}
  bool evaluate(const double* const* p, double* r, double** J) const override {
    for (int i = 0; i < 3; ++i) r[i] = (p[0][i] - l0_[i]) / sigma_;
    if (J != nullptr && J[0] != nullptr) {
      for (int i = 0; i < 9; ++i) J[0][i] = 0.0;
      for (int i = 0; i < 3; ++i) J[0][i * 3 + i] = 1.0 / sigma_;
    }
    return true;
  }

 private:
  Vec3 l0_;
  double sigma_;
};

const Vec3 kLeverTrue(0.3, -0.07, -0.365);

// A window of `n` keyframes along a curve; `tilt` rad of roll and pitch oscillation (0: planar,
// yaw only), an antenna factor at each and odometry between consecutive ones.
struct Window {
  Window(int n, double tilt) {
    for (int k = 0; k < n; ++k) {
      const double t = 0.5 * k;
      const Quat q = Quat(Eigen::AngleAxisd(0.3 * t, Vec3::UnitZ())) *
                     Quat(Eigen::AngleAxisd(tilt * std::sin(1.3 * t), Vec3::UnitX())) *
                     Quat(Eigen::AngleAxisd(tilt * std::cos(0.9 * t), Vec3::UnitY()));
      poses.emplace_back(Vec3(2.0 * t, 0.4 * t * t, 0.0), q.normalized());
      double x[7];
      poses.back().toArray(x);
      names.push_back(state_names::navPose(k));
      states.create(names.back(), ManifoldKind::kPose, 0, x, "kernel", k);
    }
    states.create(kLever, ManifoldKind::kEuclidean, 3, kLeverTrue.data(), "gnss0");
    for (int k = 0; k < n; ++k) {
      const Vec3 z = poses[k].p + poses[k].q * kLeverTrue;
      factors.push_back(std::make_shared<AntennaFactor>(k, names[k], z, 0.02));
      if (k > 0) {
        factors.push_back(std::make_shared<RelativePoseFactor>(k, names[k - 1], names[k],
                                                               poses[k - 1].inverse() * poses[k]));
      }
    }
    prior = std::make_shared<LeverPrior>(kLeverTrue, 0.05);
  }
  ObservabilityProblem problem(bool with_measurements = true) const {
    ObservabilityProblem p;
    if (with_measurements) {
      for (const auto& f : factors) p.measurement_factors.push_back(f.get());
    }
    p.prior_factors.push_back(prior.get());
    p.calibration["gnss0"] = {kLever};
    p.variables = names;
    p.hold_below = 1.0;
    return p;
  }
  StateRegistryImpl states;
  std::vector<Pose> poses;
  std::vector<std::string> names;
  std::vector<std::shared_ptr<Factor>> factors;
  std::shared_ptr<Factor> prior;
};

Vec3 direction(const CalibrationObservability& r, int i) {
  return Vec3(r.directions[3 * i], r.directions[3 * i + 1], r.directions[3 * i + 2]);
}

TEST(CalibrationHold, PlanarMotionHoldsTheLeverArmAlongTheRotationAxisOnly) {
  Window w(20, 0.0);
  const auto result = computeCalibrationObservability(w.problem(), w.states);
  ASSERT_EQ(result.size(), 1u);
  const CalibrationObservability& r = result[0].result;
  EXPECT_EQ(r.rank, 2);
  EXPECT_EQ(r.held, (std::vector<int>{1, 0, 0}));
  EXPECT_LT(r.eigenvalues[0], 1e-6);
  EXPECT_GT(r.eigenvalues[1], 1.0);
  EXPECT_GT(std::abs(direction(r, 0).dot(Vec3::UnitZ())), 0.999);
  // Scaled by the prior's σ = 0.05 m: the scale is in the result.
  EXPECT_NEAR(result[0].sigma[0], 0.05, 1e-12);
}

TEST(CalibrationHold, ThreeDimensionalRotationObservesEveryAxis) {
  Window w(20, 0.3);
  const auto result = computeCalibrationObservability(w.problem(), w.states);
  ASSERT_EQ(result.size(), 1u);
  EXPECT_EQ(result[0].result.rank, 3);
  EXPECT_EQ(result[0].result.held, (std::vector<int>{0, 0, 0}));
}

TEST(CalibrationHold, APriorAloneNeverMakesABlockObservable) {
  Window w(20, 0.3);
  const auto result = computeCalibrationObservability(w.problem(false), w.states);
  ASSERT_EQ(result.size(), 1u);
  EXPECT_EQ(result[0].result.rank, 0);
  EXPECT_EQ(result[0].result.held, (std::vector<int>{1, 1, 1}));
}

TEST(CalibrationHold, TheGaugeDropsOutLikeHoldingTheOldestPose) {
  // Without the antenna factors' absolute positions the window has a gauge: only relative
  // information. Observe the lever arm by the antenna's displacement between keyframes in the
  // first one's frame, R_iᵀ((p_j + R_j l) − (p_i + R_i l)) (hand-eye: a 6-DoF gauge), and compare
  // with the gauge fixed by holding the oldest pose.
  Window w(12, 0.3);
  class Displacement final : public NumericFactor {
   public:
    Displacement(KeyframeId k, std::string a, std::string b, Vec3 z)
        : NumericFactor('G', k, 3, {std::move(a), std::move(b), kLever}, {7, 7, 3}), z_(z) {}
    void residual(const std::vector<const double*>& x, Eigen::VectorXd& e) const override {
      const Pose A = readPose(x[0]);
      const Pose B = readPose(x[1]);
      const Eigen::Map<const Vec3> l(x[2]);
      e = (A.q.normalized().conjugate() * ((B.p + B.q.normalized() * l) - (A.p + A.q.normalized() * l)) - z_) / 0.02;
    }
    Vec3 z_;
  };
  std::vector<std::shared_ptr<Factor>> factors;
  for (std::size_t k = 1; k < w.poses.size(); ++k) {
    const Vec3 z = w.poses[k - 1].q.conjugate() * ((w.poses[k].p + w.poses[k].q * kLeverTrue) -
                                                    (w.poses[k - 1].p + w.poses[k - 1].q * kLeverTrue));
    factors.push_back(std::make_shared<Displacement>(static_cast<KeyframeId>(k), w.names[k - 1], w.names[k], z));
    factors.push_back(std::make_shared<RelativePoseFactor>(static_cast<KeyframeId>(k), w.names[k - 1], w.names[k],
                                                           w.poses[k - 1].inverse() * w.poses[k]));
  }
  ObservabilityProblem gauge = w.problem();
  gauge.measurement_factors.clear();
  for (const auto& f : factors) gauge.measurement_factors.push_back(f.get());
  ObservabilityProblem fixed = gauge;
  fixed.variables.erase(fixed.variables.begin());  // the oldest pose held fixed
  const auto a = computeCalibrationObservability(gauge, w.states);
  const auto b = computeCalibrationObservability(fixed, w.states);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(a[0].result.eigenvalues[i], b[0].result.eigenvalues[i],
                1e-4 * std::max(1.0, b[0].result.eigenvalues[i]))  // numerical Jacobians
        << i;
  }
  EXPECT_EQ(a[0].result.rank, 3);
}

// An IMU-stiff chain: the relative motion between consecutive keyframes known to σ (metres, and
// the same for the quaternion's coefficients), in the world frame. Linear in the ambient
// parameters, with exact Jacobians: e = ((p_b − p_a − d), (q_b − Q(q_ab) q_a)) / σ, Q(q_ab) the
// left-multiplication matrix of q_ab.
class StiffChainFactor final : public Factor {
 public:
  StiffChainFactor(KeyframeId k, std::string a, std::string b, const Pose& A, const Pose& B, double sigma)
      : Factor('I', k, 7, {std::move(a), std::move(b)}), d_(B.p - A.p), sigma_(sigma) {
    const Quat q_ab = B.q * A.q.conjugate();
    const double w = q_ab.w(), x = q_ab.x(), y = q_ab.y(), z = q_ab.z();
    // On [x y z w] coefficients: (q_ab ⊗ q).coeffs() = L · q.coeffs().
    L_ << w, -z, y, x,  //
        z, w, -x, y,    //
        -y, x, w, z,    //
        -x, -y, -z, w;
  }
  bool evaluate(const double* const* p, double* r, double** J) const override {
    const Eigen::Map<const Eigen::Matrix<double, 7, 1>> a(p[0]), b(p[1]);
    Eigen::Map<Eigen::Matrix<double, 7, 1>> e(r);
    e.head<3>() = (b.head<3>() - a.head<3>() - d_) / sigma_;
    e.tail<4>() = (b.tail<4>() - L_ * a.tail<4>()) / sigma_;
    if (J == nullptr) return true;
    for (int i = 0; i < 2; ++i) {
      if (J[i] == nullptr) continue;
      Eigen::Map<Eigen::Matrix<double, 7, 7, Eigen::RowMajor>> Ji(J[i]);
      Ji.setZero();
      const double sign = i == 0 ? -1.0 : 1.0;
      Ji.topLeftCorner<3, 3>() = sign * Eigen::Matrix3d::Identity() / sigma_;
      Ji.bottomRightCorner<4, 4>() =
          i == 0 ? Eigen::Matrix4d(-L_ / sigma_) : Eigen::Matrix4d(Eigen::Matrix4d::Identity() / sigma_);
    }
    return true;
  }

 private:
  Vec3 d_;
  Eigen::Matrix4d L_;
  double sigma_;
};

// The attitude against its value, e = (q − q0) / σ on the quaternion's coefficients (what
// gravity and the GNSS heading tell an IMU-GNSS window): without it the chain's common rotation
// of every attitude in the body frame would trade against the lever arm.
class AttitudeFactor final : public Factor {
 public:
  AttitudeFactor(KeyframeId k, std::string pose, const Quat& q0, double sigma)
      : Factor('I', k, 4, {std::move(pose)}), q0_(q0.coeffs()), sigma_(sigma) {}
  bool evaluate(const double* const* p, double* r, double** J) const override {
    Eigen::Map<Eigen::Vector4d> e(r);
    e = (Eigen::Map<const Eigen::Vector4d>(p[0] + 3) - q0_) / sigma_;
    if (J != nullptr && J[0] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 4, 7, Eigen::RowMajor>> J0(J[0]);
      J0.setZero();
      J0.rightCols<4>() = Eigen::Matrix4d::Identity() / sigma_;
    }
    return true;
  }

 private:
  Eigen::Vector4d q0_;
  double sigma_;
};

// A window as the urban IG one is, in miniature: GNSS-like fixes (σ 5 cm) pin the absolute
// position only weakly beside an IMU-stiff relative chain (σ 1e-7), so the navigation states'
// weakest directions have ~1e-12 of the largest information in H — not a gauge: the fixes
// observe them. Driving straight, the lever arm trades exactly against a shift of every
// position: no direction of it is observable. A 90° turn in the middle makes x and y observable,
// z not. (The elimination in H through a pivoted LDLᵀ took the weak directions for a gauge and
// read the straight window's lever arm as observed: scaled eigenvalues of 80 on every axis, the
// fixes' whole information.)
TEST(CalibrationHold, AWeaklyPinnedPositionIsNotAGauge) {
  for (const bool turn : {false, true}) {
    StateRegistryImpl states;
    std::vector<std::string> names;
    std::vector<Pose> poses;
    std::vector<std::shared_ptr<Factor>> factors;
    const int n = 20;
    for (int k = 0; k < n; ++k) {
      const double yaw = turn ? 0.5 * M_PI / (1.0 + std::exp(-(k - 9.5) * 1.5)) : 0.3;
      Vec3 p(100.0 + 1.3 * k, -40.0 + 0.2 * k, 5.0);
      poses.emplace_back(p, Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ())));
      double x[7];
      poses.back().toArray(x);
      names.push_back(state_names::navPose(k));
      states.create(names.back(), ManifoldKind::kPose, 0, x, "kernel", k);
    }
    states.create(kLever, ManifoldKind::kEuclidean, 3, kLeverTrue.data(), "gnss0");
    for (int k = 0; k < n; ++k) {
      factors.push_back(std::make_shared<AntennaFactor>(k, names[k], poses[k].p + poses[k].q * kLeverTrue, 0.05));
      factors.push_back(std::make_shared<AttitudeFactor>(k, names[k], poses[k].q, 1e-3));
      if (k > 0) {
        factors.push_back(std::make_shared<StiffChainFactor>(k, names[k - 1], names[k], poses[k - 1], poses[k], 1e-7));
      }
    }
    const LeverPrior prior(kLeverTrue, 0.1);
    ObservabilityProblem problem;
    for (const auto& f : factors) problem.measurement_factors.push_back(f.get());
    problem.prior_factors.push_back(&prior);
    problem.calibration["gnss0"] = {kLever};
    problem.variables = names;
    problem.hold_below = 0.01;
    const auto result = computeCalibrationObservability(problem, states);
    ASSERT_EQ(result.size(), 1u);
    const CalibrationObservability& r = result[0].result;
    if (!turn) {
      // Exactly 0 but for rounding: nothing observed, everything held.
      for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(r.eigenvalues[i]), 1e-6) << "straight, eigenvalue " << i;
      EXPECT_EQ(r.rank, 0);
      continue;
    }
    // The turn: the fixes before and after it see the lever arm in two headings. About the
    // vertical only: z stays unobservable.
    EXPECT_EQ(r.rank, 2);
    EXPECT_LT(std::abs(r.eigenvalues[0]), 1e-6);
    EXPECT_GT(std::abs(direction(r, 0).dot(Vec3::UnitZ())), 0.999);
    EXPECT_GT(r.eigenvalues[1], 0.05);
  }
}

// Per-block holding: a held direction holds its part in each block where that part is a real share
// of it, not where only a rounding-level leak of it lies (which would hold a whole 1-D block).
SensorObservability twoBlocks(const Eigen::Vector4d& held_direction) {
  SensorObservability s;
  s.result.sensor = "cam0";
  s.result.blocks = {"calib/cam0/lever", "calib/cam0/dt"};
  s.result.tangent_size = 4;
  s.offsets = {0, 3};
  s.sizes = {3, 1};
  s.sigma = Eigen::Vector4d(0.05, 0.05, 0.05, 0.02);
  // Row i of `directions` is eigenvector i: the held one first, the rest completing a basis.
  const Eigen::Vector4d v = held_direction.normalized();
  const Eigen::HouseholderQR<Eigen::Matrix4d> qr(v * v.transpose() + 1e-9 * Eigen::Matrix4d::Identity());
  Eigen::Matrix4d basis = qr.householderQ();
  basis.col(0) = v;
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 4; ++k) s.result.directions.push_back(basis(k, i));
  }
  s.result.held = {1, 0, 0, 0};
  s.result.eigenvalues = {1e-3, 5, 5, 5};
  return s;
}

TEST(CalibrationHold, ALeakOfAHeldDirectionDoesNotHoldAnotherBlock) {
  // Held: the lever arm's z, with 1e-3 of it in the offset (as a window's eigen-decomposition
  // gives it): the offset stays free, the lever arm loses z only.
  const SensorObservability s = twoBlocks(Eigen::Vector4d(0, 0, 1, 1e-3));
  const Eigen::MatrixXd lever = freeBasisOfBlock(s, 0);
  ASSERT_EQ(lever.cols(), 2);
  EXPECT_LT(lever.row(2).norm(), 1e-9);
  EXPECT_EQ(freeBasisOfBlock(s, 1).cols(), 1);
  // A direction shared for real (half its length in each): both blocks hold their part.
  const SensorObservability shared = twoBlocks(Eigen::Vector4d(0, 0, 1, 1));
  EXPECT_EQ(freeBasisOfBlock(shared, 0).cols(), 2);
  EXPECT_EQ(freeBasisOfBlock(shared, 1).cols(), 0);
  // Just below and at the share that counts.
  EXPECT_EQ(freeBasisOfBlock(twoBlocks(Eigen::Vector4d(0, 0, 1, 0.9 * kHeldPartMin)), 1).cols(), 1);
  EXPECT_EQ(freeBasisOfBlock(twoBlocks(Eigen::Vector4d(0, 0, 1, 1.1 * kHeldPartMin)), 1).cols(), 0);
}

// Through the graph manager: the held direction is not updated by the solve, the others are.
TEST(CalibrationHold, TheSolveMovesOnlyTheFreeDirections) {
  GraphOptions options;
  options.keyframe.min_interval = 0;
  options.keyframe.max_interval = seconds(0.5);
  options.window = 30;
  options.lm_iterations_first = 20;
  options.lm_iterations_second = 20;
  GraphFixture f(options);
  // FakePropagation's poses: yaw 0.2 t about z after a constant roll of 0.05 rad: the rotation
  // axis in the body frame is Rx(0.05)ᵀ z.
  auto gnss = f.addSensor("gnss0", modality::kGnss);
  const Vec3 guess = kLeverTrue + Vec3(0.02, -0.02, 0.02);
  f.states.create(kLever, ManifoldKind::kEuclidean, 3, guess.data(), "gnss0");
  KeyframeId emitted = kNoKeyframe;
  gnss->on_emit = [&](WindowBatch& batch) {
    if (emitted == kNoKeyframe) batch.add(std::make_shared<LeverPrior>(guess, 0.05));
    for (const KeyframeInfo& k : f.graph->keyframes()) {
      if (emitted != kNoKeyframe && k.id <= emitted) continue;
      const Pose T = FakePropagation::poseAt(toSeconds(k.stamp));
      batch.add(std::make_shared<AntennaFactor>(k.id, state_names::navPose(k.id), T.p + T.q * kLeverTrue, 0.01));
      if (k.id > 0) {
        const Pose T_prev = FakePropagation::poseAt(toSeconds(k.stamp) - 0.5);
        batch.add(std::make_shared<RelativePoseFactor>(k.id, state_names::navPose(k.id - 1),
                                                       state_names::navPose(k.id), T_prev.inverse() * T));
      }
      emitted = k.id;
    }
  };
  WindowRecord last;
  for (int k = 0; k < 24; ++k) {
    f.graph->scheduleKeyframe(seconds(0.5 * k));
    last = f.graph->solveWindow().record;
  }
  const auto obs = f.graph->calibrationObservability("gnss0");
  ASSERT_TRUE(obs);
  EXPECT_EQ(obs->rank, 2);
  EXPECT_EQ(obs->held, (std::vector<int>{1, 0, 0}));
  const Vec3 axis = Quat(Eigen::AngleAxisd(0.05, Vec3::UnitX())).conjugate() * Vec3::UnitZ();
  EXPECT_GT(std::abs(direction(*obs, 0).dot(axis)), 0.999);
  const Vec3 l(f.states.find(kLever));
  // Along the axis: still the guess's component (to the wobble of the window-by-window estimate
  // of the axis, far below the guess's 2 cm error); across it: moved towards the truth, as far as
  // the data outweighs the 5 cm prior at the guess (scaled eigenvalues of a few: the MAP keeps a
  // share of the guess's error).
  EXPECT_NEAR(axis.dot(l), axis.dot(guess), 2e-4);
  auto across = [&](const Vec3& v) { return (v - kLeverTrue) - axis.dot(v - kLeverTrue) * axis; };
  EXPECT_LT(across(l).norm(), 0.5 * across(guess).norm());
  // calibration.csv's columns for it.
  bool has_rank = false;
  for (const ReportValue& v : last.calibration) has_rank = has_rank || v.key == "gnss0.calib_rank";
  EXPECT_TRUE(has_rank);
}

}  // namespace
}  // namespace vilog::kernel::test
