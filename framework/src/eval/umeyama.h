#pragma once
#include <string>

#include <Eigen/Core>

#include "eval/trajectory.h"

namespace vilog::eval {

/// A similarity transform x' = s·R·x + t (an SE(3) transform when s = 1).
struct Sim3Transform {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double s = 1.0;

  /// The 4×4 matrix [s·R t; 0 1].
  Eigen::Matrix4d matrix() const;
  /// Applies the transform to a pose as evo's PosePath3D.align does: the position is scaled
  /// first, then the rigid part is applied from the left: p' = R·(s·p) + t, R' = R·R_p.
  Pose apply(const Pose& T) const;
  /// The same on a 4×4 pose matrix (the result is again [R' p'; 0 1], not a Sim(3) matrix).
  Eigen::Matrix4d apply(const Eigen::Matrix4d& T) const;
};

/// How the estimate is aligned onto the ground truth before the errors are computed.
///  kNone: as it is; kSe3: Umeyama rotation + translation (evo `-a`); kSim3: Umeyama rotation,
///  translation and scale (evo `-as`, for monocular estimates).
enum class Alignment { kNone, kSe3, kSim3 };

/// "none", "se3" or "sim3"; throws std::invalid_argument naming the text otherwise.
Alignment parseAlignment(const std::string& name);
std::string alignmentName(Alignment alignment);

/// Umeyama's least-squares similarity (IEEE PAMI 13(4), 1991, eqs. 34–43) mapping the columns of
/// `src` onto those of `dst`: dst ≈ s·R·src + t; s = 1 unless `with_scale`. This is what evo's
/// geometry.umeyama_alignment computes (Eigen::umeyama is the same algorithm). Throws
/// vilog::InputError when the point sets differ in size, or when the cross-covariance has rank
/// below 2 (fewer than three non-collinear points), as evo refuses then.
Sim3Transform umeyamaAlignment(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst,
                               bool with_scale);

/// How well the matched positions fix an alignment's rotation about their own principal line:
/// a rotation δθ about that line moves a point at distance r from it by r·δθ, so with the
/// aligned estimate's positions off the ground truth's by e_rms, the least-squares rotation is
/// known to about e_rms / sqrt(Σ r²) (rad). On a trajectory that never leaves one straight the
/// points' distances are their noise, and this reaches degrees: the rotation errors after
/// alignment then measure the alignment, not the estimate. Returns the value in degrees
/// (infinity when the points lie exactly on a line); both sets associated pose by pose, the
/// estimate already aligned.
double alignmentAxisSigmaDeg(const PoseMatrices& aligned_estimate, const PoseMatrices& groundtruth);
/// Whether the rotation errors after alignment (RMSE `are_deg`) measure the alignment rather than
/// the estimate: its rotation about the line is uncertain by more than a tenth of a degree and by
/// more than a quarter of those errors. `vilog eval` and `vilog run` warn then.
bool alignmentRotationIsWeak(double axis_sigma_deg, double are_deg);

/// Aligns `estimate` (already associated pose by pose with `groundtruth`) onto the ground truth
/// using all matched positions (evo's n_to_align = -1), in place, and returns the transform used
/// (the identity for kNone). Throws vilog::InputError as umeyamaAlignment does, or when the two
/// differ in length.
Sim3Transform alignTrajectory(Trajectory& estimate, const Trajectory& groundtruth,
                              Alignment alignment);
/// The same on pose matrices.
Sim3Transform alignPoses(PoseMatrices& estimate, const PoseMatrices& groundtruth,
                         Alignment alignment);

}  // namespace vilog::eval
