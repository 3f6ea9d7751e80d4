#include "point_to_plane_registration.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <ceres/ceres.h>

#include "point_to_plane_residual.h"
#include "vilog/manifold.h"
#include "vilog/so3.h"

namespace vilog::lidar {
namespace {

// The SDK's pose manifold (p' = p + δp, q' = Exp(δθ) ⊗ q) for Ceres.
class PoseCeresManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 7; }
  int TangentSize() const override { return 6; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    return pose_.plus(x, delta, x_plus_delta);
  }
  bool PlusJacobian(const double* x, double* jacobian) const override { return pose_.plusJacobian(x, jacobian); }
  bool Minus(const double* y, const double* x, double* y_minus_x) const override { return pose_.minus(y, x, y_minus_x); }
  bool MinusJacobian(const double* x, double* jacobian) const override { return pose_.minusJacobian(x, jacobian); }

 private:
  PoseManifold pose_;
};

// One correspondence's residual r = n_jᵀ (T_target_source p_source) + d_j on the 7-value pose.
class PointToPlaneCost final : public ceres::SizedCostFunction<1, 7> {
 public:
  explicit PointToPlaneCost(const PlaneCorrespondence& c) : c_(c) {}
  bool Evaluate(const double* const* parameters, double* residuals, double** jacobians) const override {
    const Pose T = Pose::fromArray(parameters[0]);
    Eigen::Matrix<double, 1, 6> J_tangent;
    const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
    residuals[0] = pointToPlaneResidual(T, c_.p_i, c_.n_j, c_.d_j, want_jacobian ? &J_tangent : nullptr);
    if (want_jacobian) {
      const Eigen::Matrix<double, 1, 7> J = ambientPoseJacobian(J_tangent, parameters[0]);
      std::copy(J.data(), J.data() + 7, jacobians[0]);
    }
    return true;
  }

 private:
  PlaneCorrespondence c_;
};

}  // namespace

RegistrationResult registerPointToPlane(const std::vector<PlanePoint>& source_points, const PlaneMap& target_map,
                                        const Pose& T_target_source_init, const RegistrationOptions& options) {
  RegistrationResult result;
  result.T_target_source = T_target_source_init;
  double x[7];
  result.T_target_source.toArray(x);
  PoseCeresManifold manifold;
  for (int round = 0; round < options.max_outer_iterations; ++round) {
    AssociationOptions association = options.association;
    const int g = std::max(1, options.gate_iterations - 1);
    const double f = std::min(1.0, static_cast<double>(round) / g);
    association.max_residual_m = options.gate_start_m * std::pow(options.gate_end_m / options.gate_start_m, f);
    const std::vector<PlaneCorrespondence> pairs =
        associatePlanes(source_points, Pose::fromArray(x), target_map, association);
    if (pairs.size() < 6)
      throw std::invalid_argument("registerPointToPlane: round " + std::to_string(round) + " found " +
                                  std::to_string(pairs.size()) + " correspondences (< 6)");
    ceres::Problem::Options problem_options;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    ceres::HuberLoss loss(options.huber_m);
    problem.AddParameterBlock(x, 7, &manifold);
    for (const PlaneCorrespondence& c : pairs) problem.AddResidualBlock(new PointToPlaneCost(c), &loss, x);
    ceres::Solver::Options solver;
    solver.linear_solver_type = ceres::DENSE_QR;
    solver.max_num_iterations = options.solver_iterations;
    solver.num_threads = 1;
    solver.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    const Pose before = Pose::fromArray(x);
    ceres::Solve(solver, &problem, &summary);
    const Pose after = Pose::fromArray(x);
    result.T_target_source = after;
    result.outer_iterations = round + 1;
    result.correspondences = static_cast<int>(pairs.size());
    double sum_sq = 0;
    for (const PlaneCorrespondence& c : pairs) {
      const double r = pointToPlaneResidual(after, c.p_i, c.n_j, c.d_j);
      sum_sq += r * r;
    }
    result.rms_residual_m = std::sqrt(sum_sq / static_cast<double>(pairs.size()));
    const double moved = (after.p - before.p).norm();
    const double turned = so3::log(after.q * before.q.inverse()).norm();
    if (round + 1 >= options.gate_iterations && moved < options.converged_translation_m &&
        turned < options.converged_rotation_rad) {
      result.converged = true;
      break;
    }
  }
  return result;
}

}  // namespace vilog::lidar
