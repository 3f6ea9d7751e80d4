#pragma once
#include <Eigen/Core>

#include "fault_setup.h"
#include "trajectory.h"

namespace vilog::sim {

/// A MovingObject placed on the scenario: a box standing on the ground that crosses in front
/// of the vehicle. Its frame: u the direction of motion (the vehicle's left at t_s, horizontal),
/// f the vehicle's horizontal heading at t_s, z up; its centre at time t is
/// p_xy(t_s) + ahead_m f + (t − t_s) speed_mps u, while |t − t_s| speed_mps <= crossing_m / 2.
class MovingBox {
 public:
  MovingBox(const MovingObject& object, const Trajectory& trajectory, double ground_z);

  /// Whether the box exists at true time t.
  bool present(double t) const;
  /// The nearest entry of the ray o + s·d (d unit) into the box at time t, s in (0, s_max], and
  /// the outward normal of the face entered; false when the ray misses it or starts inside it.
  bool cast(double t, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double s_max, double& s,
            Eigen::Vector3d& normal) const;

 private:
  double t_s_, speed_, half_time_;
  Eigen::Vector3d centre0_, u_, f_, half_;
  double reach_;  // half diagonal: a ray origin farther than s_max + reach cannot hit it
};

}  // namespace vilog::sim
