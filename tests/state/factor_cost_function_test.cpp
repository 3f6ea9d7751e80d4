// The Factor → ceres::CostFunction adapter: sizes, D = ‖e‖², rejection of non-finite or
// unwritten outputs and of plugin exceptions, Jacobians against central differences in the
// tangent space (ceres::GradientChecker with the registry's manifolds), and a small pose-prior
// problem solved with the shared manifolds and fast removal.
#include "graph/factor_cost_function.h"

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <ceres/gradient_checker.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "state/problem_options.h"
#include "state/state_registry.h"
#include "vilog/manifold.h"
#include "vilog/pose.h"
#include "vilog/so3.h"

namespace vilog::kernel {
namespace {

using ::testing::HasSubstr;
using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;
using RowMajorX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The ambient Jacobian J_a with J_a · PlusJacobian(x) = J_t, from a tangent Jacobian J_t: the
// pseudo-inverse of the manifold's PlusJacobian, computed here from the SDK's PlusJacobian only.
RowMajorX tangentToAmbient(const Manifold& manifold, const double* x, const RowMajorX& J_t) {
  RowMajorX P(manifold.ambientSize(), manifold.tangentSize());
  EXPECT_TRUE(manifold.plusJacobian(x, P.data()));
  const Eigen::MatrixXd pseudo_inverse = (P.transpose() * P).inverse() * P.transpose();
  return J_t * pseudo_inverse;
}

// How the test factor writes its pose Jacobian: the right way, or one of the mistakes the
// gradient check must catch.
enum class JacobianMode {
  kCorrect,            // left-perturbation tangent Jacobian, mapped through PlusJacobian
  kRightPerturbation,  // the tangent Jacobian of q' = q ⊗ Exp(δθ): the other convention
  kTangentPadded,      // [J_t | 0]: the VINS-style layout, wrong with the SDK's PlusJacobian
};

// A landmark seen from the body: e = S (R_w_bᵀ (l_w − p_w_b) − z_b), blocks
// [nav/0/pose (kPose: p_w_b, q_w_b), feat/l/0 (R^3: l_w)]. S is upper-triangular, dense.
class LandmarkInBodyFactor final : public Factor {
 public:
  LandmarkInBodyFactor(const Vec3& z_b, const Mat3& S, JacobianMode mode)
      : Factor('V', 0, 3, {"nav/0/pose", "feat/l/0"}), z_b_(z_b), S_(S), mode_(mode) {}

  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override {
    const Vec3 p_w_b(parameters[0][0], parameters[0][1], parameters[0][2]);
    // The rotation matrix of the (possibly not unit: numeric differences step off the sphere)
    // quaternion, by the unit-quaternion formula.
    const Eigen::Quaterniond q_w_b(parameters[0][6], parameters[0][3], parameters[0][4],
                                   parameters[0][5]);
    const Mat3 R_w_b = q_w_b.toRotationMatrix();
    const Vec3 l_w(parameters[1][0], parameters[1][1], parameters[1][2]);
    const Vec3 d_w = l_w - p_w_b;
    Eigen::Map<Vec3> e(residuals);
    e = S_ * (R_w_b.transpose() * d_w - z_b_);
    if (jacobians == nullptr) return true;
    if (jacobians[0] != nullptr) {
      // Left perturbation: R' = Exp(δθ) R, p' = p + δp:
      //   ∂e/∂δp = −S Rᵀ,  ∂e/∂δθ = S Rᵀ [l − p]×.
      RowMajorX J_t(3, 6);
      J_t.leftCols(3) = -S_ * R_w_b.transpose();
      if (mode_ == JacobianMode::kRightPerturbation) {
        // R' = R Exp(δθ): ∂e/∂δθ = S [Rᵀ (l − p)]×.
        J_t.rightCols(3) = S_ * so3::hat(R_w_b.transpose() * d_w);
      } else {
        J_t.rightCols(3) = S_ * R_w_b.transpose() * so3::hat(d_w);
      }
      Eigen::Map<RowMajorX> J(jacobians[0], 3, 7);
      if (mode_ == JacobianMode::kTangentPadded) {
        J.setZero();
        J.leftCols(6) = J_t;
      } else {
        J = tangentToAmbient(PoseManifold(), parameters[0], J_t);
      }
    }
    if (jacobians[1] != nullptr) {
      Eigen::Map<RowMajorX>(jacobians[1], 3, 3) = S_ * R_w_b.transpose();
    }
    return true;
  }

 private:
  Vec3 z_b_;
  Mat3 S_;
  JacobianMode mode_;
};

Mat3 sqrtInformation() {
  Mat3 S;
  S << 2.0, 0.3, -0.4,  //
      0.0, 1.5, 0.2,    //
      0.0, 0.0, 3.0;
  return S;
}

struct LandmarkScene {
  StateRegistryImpl registry;
  double* pose = nullptr;
  double* landmark = nullptr;

  LandmarkScene() {
    const Pose T_w_b(Vec3(1.0, -2.0, 0.5), so3::exp(Vec3(0.4, -0.9, 2.2)));
    double x[7];
    T_w_b.toArray(x);
    pose = registry.create("nav/0/pose", ManifoldKind::kPose, 0, x, "kernel", 0);
    const double l_w[3] = {4.0, 3.0, -1.5};
    landmark = registry.create("feat/l/0", ManifoldKind::kEuclidean, 3, l_w, "cam0", 0);
  }
};

ceres::GradientChecker::ProbeResults probe(const ceres::CostFunction& cost, LandmarkScene& scene,
                                           bool* ok) {
  const std::vector<const ceres::Manifold*> manifolds = {scene.registry.manifold("nav/0/pose"),
                                                         scene.registry.manifold("feat/l/0")};
  ceres::NumericDiffOptions options;
  ceres::GradientChecker checker(&cost, &manifolds, options);
  const double* parameters[2] = {scene.pose, scene.landmark};
  ceres::GradientChecker::ProbeResults results;
  *ok = checker.Probe(parameters, 1e-6, &results);
  return results;
}

TEST(FactorCostFunction, SizesComeFromTheFactorAndTheRegistry) {
  LandmarkScene scene;
  auto factor = std::make_shared<LandmarkInBodyFactor>(Vec3::Zero(), Mat3::Identity(),
                                                       JacobianMode::kCorrect);
  const FactorCostFunction cost(factor, scene.registry);
  EXPECT_EQ(cost.num_residuals(), 3);
  EXPECT_THAT(cost.parameter_block_sizes(), ::testing::ElementsAre(7, 3));
  EXPECT_EQ(cost.factor(), factor);
  // The adapter shares the factor; it does not take it.
  EXPECT_EQ(factor.use_count(), 2);
}

TEST(FactorCostFunction, JacobiansMatchCentralDifferencesInTheTangentSpace) {
  LandmarkScene scene;
  const FactorCostFunction cost(
      std::make_shared<LandmarkInBodyFactor>(Vec3(0.2, -0.1, 1.0), sqrtInformation(),
                                             JacobianMode::kCorrect),
      scene.registry);
  bool ok = false;
  const auto results = probe(cost, scene, &ok);
  EXPECT_TRUE(ok) << results.error_log;
  EXPECT_LT(results.maximum_relative_error, 1e-6);
  ASSERT_EQ(results.local_jacobians.size(), 2u);
  EXPECT_EQ(results.local_jacobians[0].cols(), 6);  // tangent of kPose
  EXPECT_EQ(results.local_jacobians[1].cols(), 3);
}

TEST(FactorCostFunction, TheGradientCheckCatchesTheOtherPerturbationConvention) {
  LandmarkScene scene;
  const FactorCostFunction cost(
      std::make_shared<LandmarkInBodyFactor>(Vec3(0.2, -0.1, 1.0), sqrtInformation(),
                                             JacobianMode::kRightPerturbation),
      scene.registry);
  bool ok = true;
  const auto results = probe(cost, scene, &ok);
  EXPECT_FALSE(ok);
  EXPECT_GT(results.maximum_relative_error, 1e-2);
  EXPECT_THAT(results.error_log, HasSubstr("bad Jacobian"));
}

TEST(FactorCostFunction, TheGradientCheckCatchesAnUnmappedTangentJacobian) {
  LandmarkScene scene;
  const FactorCostFunction cost(
      std::make_shared<LandmarkInBodyFactor>(Vec3(0.2, -0.1, 1.0), sqrtInformation(),
                                             JacobianMode::kTangentPadded),
      scene.registry);
  bool ok = true;
  probe(cost, scene, &ok);
  EXPECT_FALSE(ok);
}

TEST(FactorCostFunction, SquaredWhitenedResidualIsTheSquaredNormOfE) {
  LandmarkScene scene;
  const Vec3 z_b(0.2, -0.1, 1.0);
  const LandmarkInBodyFactor factor(z_b, sqrtInformation(), JacobianMode::kCorrect);
  // e computed here: S (R_w_bᵀ (l_w − p_w_b) − z_b).
  const Pose T_w_b = Pose::fromArray(scene.pose);
  const Vec3 l_w(scene.landmark[0], scene.landmark[1], scene.landmark[2]);
  const Vec3 e = sqrtInformation() * (T_w_b.inverse() * l_w - z_b);
  EXPECT_NEAR(squaredWhitenedResidual(factor, scene.registry), e.squaredNorm(), 1e-12);

  double residuals[3];
  ASSERT_TRUE(evaluateFactor(factor, scene.registry, residuals));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(residuals[i], e(i), 1e-13);

  // Zero at a consistent point.
  const LandmarkInBodyFactor consistent(T_w_b.inverse() * l_w, sqrtInformation(),
                                        JacobianMode::kCorrect);
  EXPECT_NEAR(squaredWhitenedResidual(consistent, scene.registry), 0.0, 1e-24);
}

TEST(FactorCostFunction, EvaluateFactorGathersBlocksByName) {
  LandmarkScene scene;
  const LandmarkInBodyFactor factor(Vec3::Zero(), Mat3::Identity(), JacobianMode::kCorrect);
  const std::vector<double*> blocks = gatherParameterBlocks(factor, scene.registry);
  EXPECT_EQ(blocks, (std::vector<double*>{scene.pose, scene.landmark}));

  double residuals[3];
  double J0[21];
  double J1[9];
  double* jacobians[2] = {J0, J1};
  ASSERT_TRUE(evaluateFactor(factor, scene.registry, residuals, jacobians));
  // The landmark Jacobian with S = I is R_w_bᵀ, row-major.
  const Mat3 Rt = Pose::fromArray(scene.pose).q.toRotationMatrix().transpose();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(J1[3 * r + c], Rt(r, c), 1e-15);
  }
  // Only some Jacobians requested.
  double* only_landmark[2] = {nullptr, J1};
  EXPECT_TRUE(evaluateFactor(factor, scene.registry, residuals, only_landmark));
}

// A factor whose behaviour the test chooses: fails, writes NaN, leaves an output unwritten or
// throws.
enum class Misbehaviour { kNone, kReturnFalse, kNanResidual, kInfJacobian, kUnwritten, kThrow };

class MisbehavingFactor final : public Factor {
 public:
  MisbehavingFactor(Misbehaviour what, std::vector<std::string> blocks = {"x"})
      : Factor('L', 2, 2, std::move(blocks)), what_(what) {}

  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override {
    if (what_ == Misbehaviour::kReturnFalse) return false;
    if (what_ == Misbehaviour::kThrow) throw std::runtime_error("lidar0: map lookup failed");
    residuals[0] = parameters[0][0];
    residuals[1] = what_ == Misbehaviour::kNanResidual ? std::nan("") : 2.0 * parameters[0][1];
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      jacobians[0][0] = 1.0;
      jacobians[0][1] = 0.0;
      jacobians[0][2] = 0.0;
      if (what_ != Misbehaviour::kUnwritten) jacobians[0][3] = 2.0;  // else left as it was
      if (what_ == Misbehaviour::kInfJacobian) {
        jacobians[0][2] = std::numeric_limits<double>::infinity();
      }
    }
    return true;
  }

 private:
  Misbehaviour what_;
};

struct SmallScene {
  StateRegistryImpl registry;
  double* x = nullptr;
  SmallScene() {
    const double init[2] = {3.0, -1.0};
    x = registry.create("x", ManifoldKind::kEuclidean, 2, init, "lidar0");
  }
  bool evaluateWithJacobian(const ceres::CostFunction& cost) {
    double residuals[2];
    double J[4] = {0.0, 0.0, 0.0, 0.0};  // zeros: an unwritten entry must not pass as 0
    double* jacobians[1] = {J};
    const double* parameters[1] = {x};
    return cost.Evaluate(parameters, residuals, jacobians);
  }
};

TEST(FactorCostFunction, AWellBehavedFactorPasses) {
  SmallScene scene;
  const FactorCostFunction cost(std::make_shared<MisbehavingFactor>(Misbehaviour::kNone),
                                scene.registry);
  EXPECT_TRUE(scene.evaluateWithJacobian(cost));
  EXPECT_EQ(cost.failedEvaluations(), 0u);
  EXPECT_FALSE(cost.evaluationError().has_value());
  EXPECT_DOUBLE_EQ(squaredWhitenedResidual(MisbehavingFactor(Misbehaviour::kNone), scene.registry),
                   9.0 + 4.0);
}

TEST(FactorCostFunction, RejectsFailureNonFiniteAndUnwrittenOutputs) {
  for (Misbehaviour what : {Misbehaviour::kReturnFalse, Misbehaviour::kNanResidual,
                            Misbehaviour::kInfJacobian, Misbehaviour::kUnwritten}) {
    SmallScene scene;
    const FactorCostFunction cost(std::make_shared<MisbehavingFactor>(what), scene.registry);
    EXPECT_FALSE(scene.evaluateWithJacobian(cost)) << static_cast<int>(what);
    EXPECT_EQ(cost.failedEvaluations(), 1u);
    EXPECT_FALSE(cost.evaluationError().has_value());
  }
  SmallScene scene;
  EXPECT_EQ(squaredWhitenedResidual(MisbehavingFactor(Misbehaviour::kReturnFalse), scene.registry),
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(squaredWhitenedResidual(MisbehavingFactor(Misbehaviour::kNanResidual), scene.registry),
            std::numeric_limits<double>::infinity());
  double residuals[2];
  double J[4];
  double* jacobians[1] = {J};
  EXPECT_FALSE(evaluateFactor(MisbehavingFactor(Misbehaviour::kUnwritten), scene.registry,
                              residuals, jacobians));
}

TEST(FactorCostFunction, AnExceptionDoesNotCrossCeresAndIsKept) {
  SmallScene scene;
  const FactorCostFunction cost(std::make_shared<MisbehavingFactor>(Misbehaviour::kThrow),
                                scene.registry);
  EXPECT_FALSE(scene.evaluateWithJacobian(cost));
  EXPECT_FALSE(scene.evaluateWithJacobian(cost));
  ASSERT_TRUE(cost.evaluationError().has_value());
  EXPECT_THAT(*cost.evaluationError(), HasSubstr("map lookup failed"));
  EXPECT_EQ(cost.failedEvaluations(), 2u);
  // Outside Ceres, the exception reaches the caller.
  EXPECT_THROW(squaredWhitenedResidual(MisbehavingFactor(Misbehaviour::kThrow), scene.registry),
               std::runtime_error);
}

TEST(FactorCostFunction, BadFactorsAreRejectedAtConstruction) {
  SmallScene scene;
  EXPECT_THROW(FactorCostFunction(nullptr, scene.registry), std::invalid_argument);
  try {
    FactorCostFunction(std::make_shared<MisbehavingFactor>(Misbehaviour::kNone,
                                                           std::vector<std::string>{"x", "nav/9/pose"}),
                       scene.registry);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("nav/9/pose"));
    EXPECT_THAT(e.what(), HasSubstr("modality 'L'"));
  }
  EXPECT_THROW(FactorCostFunction(std::make_shared<MisbehavingFactor>(
                                      Misbehaviour::kNone, std::vector<std::string>{"x", "x"}),
                                  scene.registry),
               std::invalid_argument);
  EXPECT_THROW(FactorCostFunction(std::make_shared<MisbehavingFactor>(
                                      Misbehaviour::kNone, std::vector<std::string>{}),
                                  scene.registry),
               std::invalid_argument);
  const MisbehavingFactor unknown(Misbehaviour::kNone, {"nope"});
  EXPECT_THROW(squaredWhitenedResidual(unknown, scene.registry), std::invalid_argument);
  EXPECT_THROW(gatherParameterBlocks(unknown, scene.registry), std::invalid_argument);
}

// A whitened prior on a kPose block, e = S [p − p0; Log(q q0⁻¹)] (6), or on its position only
// against a second (Euclidean, 3) block, e = s (p − c) (3, blocks [pose, c]).
class PosePriorFactor final : public Factor {
 public:
  PosePriorFactor(const Pose& T0, double s) : Factor('P', 0, 6, {"nav/0/pose"}), T0_(T0), s_(s) {}

  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override {
    const Pose T = Pose::fromArray(parameters[0]);
    const Vec3 phi = so3::log(T.q * T0_.q.conjugate());
    Eigen::Map<Eigen::Matrix<double, 6, 1>> e(residuals);
    e.head<3>() = s_ * (T.p - T0_.p);
    e.tail<3>() = s_ * phi;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      // Log(Exp(δθ) Exp(φ)) ≈ φ + Jl⁻¹(φ) δθ.
      RowMajorX J_t = RowMajorX::Zero(6, 6);
      J_t.topLeftCorner(3, 3) = s_ * Mat3::Identity();
      J_t.bottomRightCorner(3, 3) = s_ * so3::leftJacobianInverse(phi);
      Eigen::Map<RowMajorX>(jacobians[0], 6, 7) =
          tangentToAmbient(PoseManifold(), parameters[0], J_t);
    }
    return true;
  }

 private:
  Pose T0_;
  double s_;
};

class PositionTieFactor final : public Factor {
 public:
  explicit PositionTieFactor(double s) : Factor('G', 0, 3, {"nav/0/pose", "anchor"}), s_(s) {}

  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override {
    for (int i = 0; i < 3; ++i) residuals[i] = s_ * (parameters[0][i] - parameters[1][i]);
    if (jacobians != nullptr) {
      if (jacobians[0] != nullptr) {
        Eigen::Map<RowMajorX> J(jacobians[0], 3, 7);
        J.setZero();
        J.leftCols(3) = s_ * Mat3::Identity();
      }
      if (jacobians[1] != nullptr) {
        Eigen::Map<RowMajorX>(jacobians[1], 3, 3) = -s_ * Mat3::Identity();
      }
    }
    return true;
  }

 private:
  double s_;
};

ceres::Solver::Summary solve(ceres::Problem& problem) {
  ceres::Solver::Options options;
  options.max_num_iterations = 50;
  options.function_tolerance = 1e-16;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-14;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return summary;
}

TEST(FactorCostFunction, SolvesAPosePriorProblemAndRemovesAResidual) {
  StateRegistryImpl registry;
  // Start far from the answer (rotation 2.5 rad away) and with a w < 0 representative.
  const Pose start(Vec3(10.0, -4.0, 3.0), so3::exp(Vec3(-1.0, 2.0, 0.5)));
  double x[7];
  start.toArray(x);
  for (int i = 3; i < 7; ++i) x[i] = -x[i];
  double* pose = registry.create("nav/0/pose", ManifoldKind::kPose, 0, x, "kernel", 0);
  const double c[3] = {6.0, 1.0, -2.0};
  double* anchor = registry.create("anchor", ManifoldKind::kEuclidean, 3, c, "gnss0");
  registry.setConstant("anchor", true);

  const Pose T0(Vec3(1.0, 2.0, 3.0), so3::exp(Vec3(0.3, -0.2, 0.9)));
  auto prior = std::make_shared<PosePriorFactor>(T0, 1.0);
  auto tie = std::make_shared<PositionTieFactor>(2.0);

  {
    ceres::Problem problem(windowProblemOptions());
    registry.registerAllOn(problem);
    problem.AddResidualBlock(new FactorCostFunction(prior, registry), nullptr,
                             gatherParameterBlocks(*prior, registry));
    const ceres::ResidualBlockId tie_id = problem.AddResidualBlock(
        new FactorCostFunction(tie, registry), nullptr, gatherParameterBlocks(*tie, registry));
    EXPECT_EQ(prior.use_count(), 2);  // shared with the Problem's adapter, not handed over

    const ceres::Solver::Summary summary = solve(problem);
    ASSERT_TRUE(summary.IsSolutionUsable()) << summary.FullReport();
    // Weights 1 and 4 on the position: p* = (p0 + 4 c) / 5; the anchor stays (constant).
    const Vec3 expected_p = (T0.p + 4.0 * Vec3(c[0], c[1], c[2])) / 5.0;
    EXPECT_LT((Vec3(pose[0], pose[1], pose[2]) - expected_p).norm(), 1e-9);
    const Pose solved = Pose::fromArray(pose);
    EXPECT_LT(so3::log(solved.q * T0.q.conjugate()).norm(), 1e-9);
    EXPECT_EQ(anchor[0], 6.0);
    EXPECT_EQ(anchor[2], -2.0);

    // Culling the tie: the prior alone pulls the position to p0.
    problem.RemoveResidualBlock(tie_id);
    EXPECT_EQ(problem.NumResidualBlocks(), 1);
    const ceres::Solver::Summary again = solve(problem);
    ASSERT_TRUE(again.IsSolutionUsable()) << again.FullReport();
    EXPECT_LT((Vec3(pose[0], pose[1], pose[2]) - T0.p).norm(), 1e-9);
    EXPECT_LT(so3::log(Pose::fromArray(pose).q * T0.q.conjugate()).norm(), 1e-9);
    EXPECT_NEAR(squaredWhitenedResidual(*prior, registry), 0.0, 1e-18);
    EXPECT_NEAR(squaredWhitenedResidual(*tie, registry),
                4.0 * (T0.p - Vec3(c[0], c[1], c[2])).squaredNorm(), 1e-9);
  }
  // The Problem has deleted its adapters, not the factors, nor the shared manifolds.
  EXPECT_EQ(prior.use_count(), 1);
  EXPECT_EQ(tie.use_count(), 1);
  EXPECT_EQ(registry.manifold("nav/0/pose")->AmbientSize(), 7);
}

}  // namespace
}  // namespace vilog::kernel
