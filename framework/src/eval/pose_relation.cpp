#include "eval/pose_relation.h"

#include <cmath>
#include <stdexcept>


namespace vilog::eval {

PoseRelation parsePoseRelation(const std::string& name) {
  if (name == "trans") return PoseRelation::kTranslation;
  if (name == "angle_deg") return PoseRelation::kRotationAngleDeg;
  if (name == "full") return PoseRelation::kFull;
  throw std::invalid_argument("unknown pose relation '" + name +
                              "' (expected trans, angle_deg or full)");
}

std::string poseRelationName(PoseRelation relation) {
  switch (relation) {
    case PoseRelation::kTranslation: return "trans";
    case PoseRelation::kRotationAngleDeg: return "angle_deg";
    case PoseRelation::kFull: return "full";
  }
  return "?";
}

std::string poseRelationTitle(PoseRelation relation) {
  switch (relation) {
    case PoseRelation::kTranslation: return "translation part";
    case PoseRelation::kRotationAngleDeg: return "rotation angle in degrees";
    case PoseRelation::kFull: return "full transformation";
  }
  return "?";
}

std::string poseRelationUnit(PoseRelation relation) {
  switch (relation) {
    case PoseRelation::kTranslation: return "m";
    case PoseRelation::kRotationAngleDeg: return "deg";
    case PoseRelation::kFull: return "unit-less";
  }
  return "?";
}

Eigen::Matrix4d relativePose(const Eigen::Matrix4d& A, const Eigen::Matrix4d& B) {
  Eigen::Matrix4d A_inv = Eigen::Matrix4d::Identity();
  const Eigen::Matrix3d R_inv = A.topLeftCorner<3, 3>().transpose();
  A_inv.topLeftCorner<3, 3>() = R_inv;
  A_inv.topRightCorner<3, 1>() = -R_inv * A.topRightCorner<3, 1>();
  return A_inv * B;
}

double rotationAngle(const Eigen::Matrix3d& R) {
  // Markley, "Unit quaternion from rotation matrix", J. Guidance 31(2), 2008, as in scipy:
  // q (x, y, z, w) from the largest of the diagonal and the trace, then normalised.
  const double trace = R.trace();
  int choice = 3;
  double largest = trace;
  for (int i = 0; i < 3; ++i) {
    if (R(i, i) > largest) {
      largest = R(i, i);
      choice = i;
    }
  }
  Eigen::Vector4d q;  // x, y, z, w
  if (choice == 3) {
    q << R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1), 1.0 + trace;
  } else {
    const int i = choice, j = (i + 1) % 3, k = (i + 2) % 3;
    q(i) = 1.0 - trace + 2.0 * R(i, i);
    q(j) = R(j, i) + R(i, j);
    q(k) = R(k, i) + R(i, k);
    q(3) = R(k, j) - R(j, k);
  }
  q.normalize();
  return 2.0 * std::atan2(q.head<3>().norm(), std::abs(q(3)));
}

double poseError(const Eigen::Matrix4d& E, PoseRelation relation) {
  switch (relation) {
    case PoseRelation::kTranslation: return E.topRightCorner<3, 1>().norm();
    case PoseRelation::kRotationAngleDeg:
      return rotationAngle(E.topLeftCorner<3, 3>()) * (180.0 / M_PI);
    case PoseRelation::kFull: return (E - Eigen::Matrix4d::Identity()).norm();
  }
  throw std::invalid_argument("unknown pose relation");
}

}  // namespace vilog::eval
