#pragma once
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "vilog/measurements/ground_truth.h"
#include "vilog/pose.h"
#include "vilog/time.h"

namespace vilog::conformance {

/// The body's true navigation state at one instant: pose T_w_b and velocity v_w, in the frame
/// of the ground truth (the source's: ENU at its origin for the simulator).
struct NavTruth {
  Pose T_w_b;
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();
};

/// The ground truth of a source (GroundTruthPose samples: poses only, 100 Hz from the simulator)
/// as a function of time, with the velocity the sensors' factors also need.
///
/// At time t: the degree-4 Lagrange polynomial through the five samples nearest t (fewer when
/// the truth has fewer), in position and in the rotation vector of each sample relative to the
/// middle one (q_i = Exp(φ_i) ⊗ q_c, the SDK's left perturbation); the velocity is that
/// polynomial's derivative. A sample time gives that sample's pose exactly. The simulator's
/// trajectory is a cubic B-spline in position (a cubic between its knots), so away from a knot
/// the position and velocity are exact to round-off; across a knot the error is of the order of
/// h² times the jump of the jerk (h = the sample spacing). Samples with equal stamps are kept
/// once (the first).
class TruthTrajectory {
 public:
  TruthTrajectory() = default;
  /// `samples` in non-decreasing stamp order.
  explicit TruthTrajectory(std::vector<GroundTruthPose> samples);

  bool empty() const { return samples_.empty(); }
  /// The state at `t`, or nothing outside [first sample, last sample] (or with fewer than two
  /// samples).
  std::optional<NavTruth> at(Timestamp t) const;

 private:
  std::vector<GroundTruthPose> samples_;
};

}  // namespace vilog::conformance
