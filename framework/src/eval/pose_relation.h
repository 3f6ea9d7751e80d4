#pragma once
#include <string>

#include <Eigen/Core>


namespace vilog::eval {

/// Which part of an error pose E is measured (evo's metrics.PoseRelation):
///  kTranslation      ‖t(E)‖, metres                 (evo `-r trans_part`, the default)
///  kRotationAngleDeg |angle(Log(R(E)))|, degrees     (evo `-r angle_deg`)
///  kFull             ‖E − I₄‖_F, unit-less           (evo `-r full`)
enum class PoseRelation { kTranslation, kRotationAngleDeg, kFull };

/// "trans", "angle_deg" or "full"; throws std::invalid_argument naming the text otherwise.
PoseRelation parsePoseRelation(const std::string& name);
/// The option value parsePoseRelation accepts.
std::string poseRelationName(PoseRelation relation);
/// evo's wording in titles: "translation part", "rotation angle in degrees",
/// "full transformation".
std::string poseRelationTitle(PoseRelation relation);
/// "m", "deg" or "unit-less", as evo's titles show it.
std::string poseRelationUnit(PoseRelation relation);

/// A⁻¹·B for SE(3) matrices, with A⁻¹ = [Rᵀ −Rᵀp] as evo's lie.relative_se3 computes it.
Eigen::Matrix4d relativePose(const Eigen::Matrix4d& A, const Eigen::Matrix4d& B);
/// The rotation angle of R in radians, in [0, π]: the norm of scipy's
/// Rotation.from_matrix(R).as_rotvec(), which evo's so3_log_angle uses. For an R that is not
/// exactly orthonormal (KITTI files) the quaternion is taken as scipy takes it (Markley's method:
/// the branch of the largest of R00, R11, R22, trace), so that the result agrees to rounding.
double rotationAngle(const Eigen::Matrix3d& R);
/// The error value of the SE(3) error pose E under `relation`.
double poseError(const Eigen::Matrix4d& E, PoseRelation relation);

}  // namespace vilog::eval
