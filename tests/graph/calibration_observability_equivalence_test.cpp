// The calibration observability's fast path (features folded in through their information,
// issue 9) against two references on random synthetic windows with features: the dense
// Λ_θ = J_θᵀ (I − P) J_θ of the whole whitened Jacobian (P the projection on the range of every
// other column, through an SVD), and the square-root implementation it replaced
// (calibration_observability_reference.h). The windows have an exact gauge (every factor sees
// only differences of the navigation states in three coordinates), a weakly pinned direction
// (GNSS-like fixes ~1e-10 of the chain's information in H, seeing a lever arm that trades
// exactly against that direction on a straight road), an unobservable extrinsic direction, and
// features of 2–10 observations — some coupled in pairs by a factor and some of three dimensions,
// so that both ways of eliminating a feature group run.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "calibration_observability_reference.h"
#include "graph/calibration_observability.h"
#include "state/state_registry.h"
#include "vilog/state_names.h"

namespace vilog::kernel::test {
namespace {

// e = Σ_i A_i x_i − b, fixed ambient Jacobians A_i (row-major residual × ambient).
class FixedLinearFactor final : public Factor {
 public:
  FixedLinearFactor(Modality m, KeyframeId kf, std::vector<std::string> blocks,
                    std::vector<Eigen::MatrixXd> A)
      : Factor(m, kf, static_cast<int>(A.front().rows()), std::move(blocks)), A_(std::move(A)) {}
  bool evaluate(const double* const* p, double* r, double** J) const override {
    const int dim = residualDim();
    Eigen::Map<Eigen::VectorXd> e(r, dim);
    e.setZero();
    for (std::size_t i = 0; i < A_.size(); ++i) {
      e += A_[i] * Eigen::Map<const Eigen::VectorXd>(p[i], A_[i].cols());
      if (J != nullptr && J[i] != nullptr) {
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            J[i], dim, A_[i].cols()) = A_[i];
      }
    }
    return true;
  }
  const std::vector<Eigen::MatrixXd>& A() const { return A_; }

 private:
  std::vector<Eigen::MatrixXd> A_;
};

const std::string kExtrinsic = "calib/cam0/extrinsic";
const std::string kDt = "calib/cam0/dt";
const std::string kLever = "calib/gnss0/lever_arm";

struct Window {
  StateRegistryImpl states;
  ObservabilityProblem problem;
  std::vector<std::unique_ptr<FixedLinearFactor>> factors;
  std::map<std::string, double> prior_sigma;  // per θ block (all coordinates)
};

// 20 keyframes x_k ∈ R⁶ (coordinates 0–2 "position", 3–5 "attitude") and s_k ∈ R³; a chain
// e = A(x_k − x_{k−1}) + B s_{k−1} + C s_k (15-D); the attitude pinned absolutely (gravity);
// fixes w·(x_k[0:2] + R_k l) (R_k a rotation by the heading, constant unless `turn`); features
// e = P(x_j − x_a) + Q e_c + q dt + F ρ, e_c's last coordinate seen by nothing.
void build(Window& w, int features, bool turn, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  auto random = [&](int r, int c, double scale) {
    Eigen::MatrixXd M(r, c);
    for (Eigen::Index i = 0; i < M.size(); ++i) M.data()[i] = scale * n(rng);
    return M;
  };
  const double zeros[9] = {};
  constexpr int kKeyframes = 20;
  std::vector<std::string> x, s;
  for (int k = 0; k < kKeyframes; ++k) {
    x.push_back(state_names::navPose(k));
    s.push_back(state_names::navSpeedBias(k));
    w.states.create(x.back(), ManifoldKind::kEuclidean, 6, zeros, "kernel", k);
    w.states.create(s.back(), ManifoldKind::kEuclidean, 3, zeros, "kernel", k);
    w.problem.variables.push_back(x.back());
    w.problem.variables.push_back(s.back());
  }
  w.states.create(kExtrinsic, ManifoldKind::kEuclidean, 6, zeros, "cam0");
  w.states.create(kDt, ManifoldKind::kEuclidean, 1, zeros, "cam0");
  w.states.create(kLever, ManifoldKind::kEuclidean, 2, zeros, "gnss0");
  w.problem.calibration["cam0"] = {kExtrinsic, kDt};
  w.problem.calibration["gnss0"] = {kLever};
  auto add = [&](Modality m, KeyframeId k, std::vector<std::string> blocks,
                 std::vector<Eigen::MatrixXd> A) {
    w.factors.push_back(std::make_unique<FixedLinearFactor>(m, k, std::move(blocks), std::move(A)));
  };
  const double fix_weight = 1e-5;  // the chain's information is ~1: 1e-10 of it in H
  for (int k = 0; k < kKeyframes; ++k) {
    Eigen::MatrixXd pin = Eigen::MatrixXd::Zero(3, 6);
    pin.rightCols(3) = random(3, 3, 1.0);
    add('I', k, {x[k]}, {pin});
    const double heading = turn ? 1.5 / (1.0 + std::exp(-(k - 9.5))) : 0.4;
    Eigen::MatrixXd R(2, 2);
    R << std::cos(heading), -std::sin(heading), std::sin(heading), std::cos(heading);
    Eigen::MatrixXd on_x = Eigen::MatrixXd::Zero(2, 6);
    on_x.leftCols(2) = Eigen::MatrixXd::Identity(2, 2);
    add('G', k, {x[k], kLever}, {fix_weight * on_x, fix_weight * R});
    if (k > 0) {
      const Eigen::MatrixXd A = random(15, 6, 1.0);
      add('I', k, {x[k - 1], s[k - 1], x[k], s[k]},
          {-A, random(15, 3, 1.0), A, random(15, 3, 1.0)});
    }
  }
  std::uniform_int_distribution<int> anchor(0, kKeyframes - 3);
  std::uniform_int_distribution<int> count(2, 10);
  std::uniform_real_distribution<double> scale(0.5, 50.0);
  for (int f = 0; f < features; ++f) {
    // Every 7th feature is 3-D; every 11th shares its factors with the next one.
    const int dim = f % 7 == 3 ? 3 : 1;
    const bool pair = f % 11 == 5 && f + 1 < features;
    std::vector<std::string> names = {"feat/cam0/" + std::to_string(f)};
    if (pair) names.push_back("feat/cam0/" + std::to_string(++f));
    const int a = anchor(rng);
    for (const std::string& name : names) {
      w.states.create(name, ManifoldKind::kEuclidean, dim, zeros, "cam0", a);
      w.problem.variables.push_back(name);
    }
    const int observations = std::min(count(rng), kKeyframes - a);
    const double sigma = scale(rng);
    for (int j = a + 1; j < a + observations; ++j) {
      const Eigen::MatrixXd P = random(2, 6, sigma);
      Eigen::MatrixXd Q = random(2, 6, sigma);
      Q.col(5).setZero();
      std::vector<std::string> blocks = {x[a], x[j], kExtrinsic, kDt};
      std::vector<Eigen::MatrixXd> A = {-P, P, Q, random(2, 1, sigma)};
      for (const std::string& name : names) {
        blocks.push_back(name);
        A.push_back(random(2, dim, sigma));
      }
      add('V', j, blocks, A);
    }
  }
  for (const auto& f : w.factors) w.problem.measurement_factors.push_back(f.get());
  // Priors (scale only): the lever arm's σ makes the fixes' information count.
  w.prior_sigma = {{kExtrinsic, 0.1}, {kDt, 0.01}, {kLever, 1e5}};
  for (const auto& [name, sigma] : w.prior_sigma) {
    const int size = w.states.info(name)->tangent_size;
    w.factors.push_back(std::make_unique<FixedLinearFactor>(
        'P', kNoKeyframe, std::vector<std::string>{name},
        std::vector<Eigen::MatrixXd>{Eigen::MatrixXd::Identity(size, size) / sigma}));
    w.problem.prior_factors.push_back(w.factors.back().get());
  }
  w.problem.hold_below = 1.0;
}

// The dense reference: per sensor, Λ = J_sᵀ (I − P) J_s, P the projection on the range of every
// other column (features, navigation states, the other sensors' calibration), through an SVD of
// those columns scaled to unit norm (singular values below 1e-10 of the largest: null), then
// scaled by the priors' σ; eigenvalues ascending.
std::map<std::string, Eigen::VectorXd> denseReference(const Window& w) {
  std::map<std::string, int> column;
  std::vector<std::string> others = w.problem.variables;
  for (const auto& [sensor, blocks] : w.problem.calibration) {
    others.insert(others.end(), blocks.begin(), blocks.end());
  }
  int cols = 0;
  for (const std::string& name : others) {
    column[name] = cols;
    cols += w.states.info(name)->tangent_size;
  }
  int rows = 0;
  for (const Factor* f : w.problem.measurement_factors) rows += f->residualDim();
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(rows, cols);
  int row = 0;
  for (const Factor* f : w.problem.measurement_factors) {
    const auto& A = static_cast<const FixedLinearFactor*>(f)->A();
    for (std::size_t i = 0; i < A.size(); ++i) {
      const auto c = column.find(f->blocks()[i]);  // absent: held fixed
      if (c != column.end()) J.block(row, c->second, A[i].rows(), A[i].cols()) += A[i];
    }
    row += f->residualDim();
  }
  std::map<std::string, Eigen::VectorXd> out;
  for (const auto& [sensor, blocks] : w.problem.calibration) {
    std::vector<int> mine;
    Eigen::VectorXd sigma;
    for (const std::string& b : blocks) {
      const int size = w.states.info(b)->tangent_size;
      for (int i = 0; i < size; ++i) mine.push_back(column.at(b) + i);
      sigma.conservativeResize(sigma.size() + size);
      sigma.tail(size).setConstant(w.prior_sigma.at(b));
    }
    Eigen::MatrixXd Js(rows, static_cast<Eigen::Index>(mine.size()));
    Eigen::MatrixXd Jo(rows, cols - static_cast<Eigen::Index>(mine.size()));
    int o = 0;
    for (int c = 0; c < cols; ++c) {
      if (std::find(mine.begin(), mine.end(), c) != mine.end()) continue;
      const double norm = J.col(c).norm();
      Jo.col(o++) = norm > 0.0 ? Eigen::VectorXd(J.col(c) / norm) : Eigen::VectorXd(J.col(c));
    }
    for (std::size_t i = 0; i < mine.size(); ++i) Js.col(static_cast<Eigen::Index>(i)) = J.col(mine[i]);
    const Eigen::BDCSVD<Eigen::MatrixXd> svd(Jo, Eigen::ComputeThinU);
    const Eigen::VectorXd& sv = svd.singularValues();
    Eigen::Index rank = 0;
    while (rank < sv.size() && sv[rank] > 1e-10 * sv[0]) ++rank;
    const Eigen::MatrixXd U = svd.matrixU().leftCols(rank);
    const Eigen::MatrixXd residual = Js - U * (U.transpose() * Js);
    const Eigen::MatrixXd lambda = sigma.asDiagonal() * (residual.transpose() * residual) * sigma.asDiagonal();
    out[sensor] = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(lambda).eigenvalues();
  }
  return out;
}

// Eigenvalues within `tolerance` of the largest; the hold decisions equal.
void expectSame(const std::vector<SensorObservability>& a, const std::map<std::string, Eigen::VectorXd>& ref,
                double hold_below, const std::string& what, double tolerance = 1e-8) {
  ASSERT_EQ(a.size(), ref.size()) << what;
  for (const SensorObservability& s : a) {
    const Eigen::VectorXd& e = ref.at(s.result.sensor);
    ASSERT_EQ(static_cast<Eigen::Index>(s.result.eigenvalues.size()), e.size());
    // Relative to the largest eigenvalue, or to the threshold where all are below it (an
    // unobservable block: rounding only).
    const double largest = std::max(e.cwiseAbs().maxCoeff(), hold_below);
    for (Eigen::Index i = 0; i < e.size(); ++i) {
      EXPECT_NEAR(s.result.eigenvalues[static_cast<std::size_t>(i)], e[i], tolerance * largest)
          << what << ", " << s.result.sensor << " eigenvalue " << i;
      // The hold decision, wherever the reference is not within its tolerance of the threshold.
      if (std::abs(e[i] - hold_below) > tolerance * largest) {
        EXPECT_EQ(s.result.held[static_cast<std::size_t>(i)], e[i] >= hold_below ? 0 : 1)
            << what << ", " << s.result.sensor << " eigenvalue " << i;
      }
    }
  }
}

std::map<std::string, Eigen::VectorXd> eigenvaluesOf(const std::vector<SensorObservability>& r) {
  std::map<std::string, Eigen::VectorXd> out;
  for (const SensorObservability& s : r) {
    out[s.result.sensor] = Eigen::Map<const Eigen::VectorXd>(s.result.eigenvalues.data(),
                                                             static_cast<Eigen::Index>(s.result.eigenvalues.size()));
  }
  return out;
}

// The dense reference's own accuracy: the lever arm's eigenvalues (seen through fixes at 1e-5 of
// the chain's weight) come out of its SVD to ~1e-8 of the largest (the square-root reference
// agrees with the fast path to ~3e-9 there).
constexpr double kDenseTolerance = 5e-8;

TEST(CalibrationObservabilityEquivalence, FastPathEqualsTheDenseReferenceAndTheSquareRootOne) {
  for (const int features : {0, 5, 60, 250}) {
    for (const bool turn : {false, true}) {
      for (unsigned seed = 1; seed <= 3; ++seed) {
        Window w;
        build(w, features, turn, seed);
        const std::string what = std::to_string(features) + " features, " + (turn ? "turn" : "straight") +
                                 ", seed " + std::to_string(seed);
        const auto fast = computeCalibrationObservability(w.problem, w.states);
        const auto dense = denseReference(w);
        const auto old = eigenvaluesOf(reference::computeCalibrationObservability(w.problem, w.states));
        ASSERT_EQ(fast.size(), 2u);
        const SensorObservability& cam = fast[0];
        const SensorObservability& gnss = fast[1];
        ASSERT_EQ(gnss.result.sensor, "gnss0");
        // What the window is built to show: the lever arm unobservable on the straight road and
        // observed in the turn, through the weakly pinned positions (which are no gauge: taken
        // for one, the straight road would observe the lever arm by the fixes' whole
        // information); the extrinsic's last coordinate unobservable.
        EXPECT_EQ(gnss.result.rank, turn ? 2 : 0) << what;
        if (features >= 60) {
          EXPECT_EQ(cam.result.rank, 6) << what;
        }
        if (turn) {
          expectSame(fast, dense, w.problem.hold_below, what + " (dense)", kDenseTolerance);
          expectSame(fast, old, w.problem.hold_below, what + " (square root)");
          continue;
        }
        // Straight: the lever arm's Λ is rounding (~1e-15) in every implementation, and
        // eliminating it from the camera's (the other sensor's calibration, a pivoted LDLᵀ of
        // the diagonally scaled Λ_Θ) gives results that depend on that rounding (dense and
        // square-root references differ by 1e-3 there). Compare the lever arm on its own, and
        // the camera with the lever arm held fixed.
        expectSame({gnss}, {{"gnss0", dense.at("gnss0")}}, w.problem.hold_below, what + " (dense)", kDenseTolerance);
        expectSame({gnss}, {{"gnss0", old.at("gnss0")}}, w.problem.hold_below, what + " (square root)");
        w.problem.calibration.erase("gnss0");
        const auto fast_cam = computeCalibrationObservability(w.problem, w.states);
        expectSame(fast_cam, denseReference(w), w.problem.hold_below, what + ", lever fixed (dense)", kDenseTolerance);
        expectSame(fast_cam, eigenvaluesOf(reference::computeCalibrationObservability(w.problem, w.states)),
                   w.problem.hold_below, what + ", lever fixed (square root)");
      }
    }
  }
}

}  // namespace
}  // namespace vilog::kernel::test
