#pragma once
#include <vector>

#include "plane_association.h"
#include "plane_points.h"
#include "vilog/pose.h"

namespace vilog::lidar {

/// A pose-only scan-to-scan registration: the source's plane points against planes fitted in
/// the target's cloud, point-to-plane residuals (point_to_plane_residual.h, analytic Jacobian)
/// solved with Ceres (Levenberg–Marquardt, Huber loss), re-associated after each solve.
///   association            how correspondences are made (N, gates, plane validity).
///   gate_start_m / gate_end_m  the residual gate of association shrinks geometrically from the
///                          first to the last value over `gate_iterations` outer iterations (a
///                          wide gate first, to pull a poor initial guess in).
///   max_outer_iterations   associate + solve rounds at most.
///   solver_iterations      LM iterations per round.
///   huber_m                the Huber loss scale, m.
///   converged_translation_m / converged_rotation_rad   a round that moves the pose less than
///                          both stops the loop.
struct RegistrationOptions {
  AssociationOptions association;
  double gate_start_m = 1.0;
  double gate_end_m = 0.2;
  int gate_iterations = 5;
  int max_outer_iterations = 30;
  int solver_iterations = 10;
  double huber_m = 0.1;
  double converged_translation_m = 1e-4;
  double converged_rotation_rad = 1e-5;
};

struct RegistrationResult {
  Pose T_target_source;
  int outer_iterations = 0;
  int correspondences = 0;     // of the last round
  double rms_residual_m = 0;   // of the last round's correspondences at the result
  bool converged = false;
};

/// T_target_source from the source's plane points (in the source frame) and the target's map,
/// starting at T_target_source_init. Throws std::invalid_argument when a round finds fewer than
/// 6 correspondences (the pose is not determined).
RegistrationResult registerPointToPlane(const std::vector<PlanePoint>& source_points, const PlaneMap& target_map,
                                        const Pose& T_target_source_init,
                                        const RegistrationOptions& options = {});

}  // namespace vilog::lidar
