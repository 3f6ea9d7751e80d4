#include "reprojection_factor.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "vilog/manifold.h"
#include "vilog/so3.h"
#include "vilog/state_names.h"

namespace vilog::camera {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;
using Offset = ReprojectionFactor::OffsetMode;

std::string text(const std::string& feature, const ReprojectionFactor::Observation& i,
                 const ReprojectionFactor::Observation& j) {
  return "reprojection factor of '" + feature + "' (anchored at keyframe " +
         std::to_string(i.keyframe) + ", seen in keyframe " + std::to_string(j.keyframe) + ")";
}

bool finite(const ReprojectionFactor::Observation& o) {
  return o.xy.allFinite() && o.velocity.allFinite() && std::isfinite(o.dt0_s);
}

std::vector<std::string> blockNames(const std::string& feature,
                                    const ReprojectionFactor::Observation& i,
                                    const ReprojectionFactor::Observation& j,
                                    const ReprojectionFactor::Calibration& calib) {
  if (i.keyframe == j.keyframe) {
    throw std::invalid_argument(text(feature, i, j) + ": a keyframe against itself");
  }
  std::vector<std::string> names{state_names::navPose(i.keyframe), state_names::navPose(j.keyframe)};
  if (calib.extrinsic_block) names.push_back(*calib.extrinsic_block);
  names.push_back(feature);
  if (calib.offset_mode == Offset::kShared) {
    names.push_back(calib.dt_block_i);
  } else if (calib.offset_mode == Offset::kPerKeyframe) {
    if (calib.dt_block_i == calib.dt_block_j) {
      throw std::invalid_argument(text(feature, i, j) + ": the two per-keyframe offsets are one block");
    }
    names.push_back(calib.dt_block_i);
    names.push_back(calib.dt_block_j);
  }
  return names;
}

// Maps a tangent Jacobian (2 × 6) of a kPose block to the ambient one (2 × 7, row-major).
void poseJacobian(const Eigen::Matrix<double, 2, 6>& J_tangent, const double* x, double* out) {
  Eigen::Matrix<double, 6, 7, Eigen::RowMajor> minus_jacobian;
  PoseManifold().minusJacobian(x, minus_jacobian.data());
  Eigen::Map<Eigen::Matrix<double, 2, 7, Eigen::RowMajor>> J_ambient(out);
  J_ambient = J_tangent * minus_jacobian;
}

Matrix3d rotationOf(const double* x) {
  return Eigen::Quaterniond(x[6], x[3], x[4], x[5]).normalized().toRotationMatrix();
}

}  // namespace

ReprojectionFactor::ReprojectionFactor(const std::string& feature_block, const Observation& anchor,
                                       const Observation& observer,
                                       const Eigen::Matrix2d& sqrt_information,
                                       const Calibration& calibration)
    : Factor(modality::kVisual, observer.keyframe, 2,
             blockNames(feature_block, anchor, observer, calibration)),
      anchor_(anchor),
      observer_(observer),
      sqrt_information_(sqrt_information),
      calib_(calibration) {
  const std::string what = text(feature_block, anchor, observer);
  if (!finite(anchor_) || !finite(observer_) || !sqrt_information_.allFinite()) {
    throw std::invalid_argument(what + ": non-finite observation or information");
  }
  if (!(std::fabs(sqrt_information_.determinant()) > 1e-12)) {
    throw std::invalid_argument(what + ": singular square-root information");
  }
  if (!calib_.T_b_c.p.allFinite() || !calib_.T_b_c.q.coeffs().allFinite() ||
      !(calib_.T_b_c.q.norm() > 0.5) || !std::isfinite(calib_.dt_s)) {
    throw std::invalid_argument(what + ": non-finite constant T_b_c or dt");
  }
  calib_.T_b_c.q.normalize();
  int next = 2;
  if (calib_.extrinsic_block) extrinsic_ = next++;
  feature_ = next++;
  if (calib_.offset_mode == Offset::kShared) {
    dt_i_ = dt_j_ = next++;
  } else if (calib_.offset_mode == Offset::kPerKeyframe) {
    dt_i_ = next++;
    dt_j_ = next++;
  }
}

bool ReprojectionFactor::evaluate(const double* const* parameters, double* residuals,
                                  double** jacobians) const {
  const double* x_i = parameters[0];
  const double* x_j = parameters[1];
  const Vector3d p_i(x_i[0], x_i[1], x_i[2]);
  const Vector3d p_j(x_j[0], x_j[1], x_j[2]);
  const Matrix3d R_i = rotationOf(x_i);
  const Matrix3d R_j = rotationOf(x_j);
  Vector3d p_b_c = calib_.T_b_c.p;
  Matrix3d R_b_c = calib_.T_b_c.q.toRotationMatrix();
  if (extrinsic_ >= 0) {
    const double* e = parameters[extrinsic_];
    p_b_c = Vector3d(e[0], e[1], e[2]);
    R_b_c = rotationOf(e);
  }
  const double lambda = parameters[feature_][0];
  const double dt_i = dt_i_ >= 0 ? parameters[dt_i_][0] : calib_.dt_s;
  const double dt_j = dt_j_ >= 0 ? parameters[dt_j_][0] : calib_.dt_s;
  const double delta_i = dt_i - anchor_.dt0_s;
  const double delta_j = dt_j - observer_.dt0_s;
  if (!std::isfinite(lambda) || !(std::fabs(lambda) > 1e-12)) return false;

  // Eq. 8: both observations moved to their keyframes' times.
  const Vector3d m_i(anchor_.xy.x() - delta_i * anchor_.velocity.x(),
                     anchor_.xy.y() - delta_i * anchor_.velocity.y(), 1.0);
  const Vector2d z_j = observer_.xy - delta_j * observer_.velocity;
  // Eq. 6–7: the anchor's ray at depth 1/λ through the two keyframe poses.
  const Vector3d P_ci = m_i / lambda;
  const Vector3d c_rot = R_b_c * P_ci;
  const Vector3d P_bi = c_rot + p_b_c;
  const Vector3d RP_bi = R_i * P_bi;
  const Vector3d P_w = RP_bi + p_i;
  const Vector3d u = P_w - p_j;
  const Vector3d P_bj = R_j.transpose() * u;
  const Vector3d q = P_bj - p_b_c;
  const Vector3d P_cj = R_b_c.transpose() * q;
  const double z = P_cj.z();
  if (!std::isfinite(z) || !(std::fabs(z) > 1e-9)) return false;
  const Vector2d projected(P_cj.x() / z, P_cj.y() / z);
  Eigen::Map<Vector2d> e(residuals);
  e = sqrt_information_ * (projected - z_j);
  if (!e.allFinite()) return false;
  if (jacobians == nullptr) return true;

  Eigen::Matrix<double, 2, 3> d_pi;
  d_pi << 1.0 / z, 0.0, -P_cj.x() / (z * z), 0.0, 1.0 / z, -P_cj.y() / (z * z);
  const Eigen::Matrix<double, 2, 3> A = sqrt_information_ * d_pi;
  const Eigen::Matrix<double, 2, 3> A_w = A * R_b_c.transpose() * R_j.transpose();  // ∂e/∂P_w
  const Matrix3d R_ji = R_j.transpose() * R_i;
  const Eigen::Matrix<double, 2, 3> A_ci = A * R_b_c.transpose() * R_ji * R_b_c;    // ∂e/∂P_ci

  if (jacobians[0] != nullptr) {
    Eigen::Matrix<double, 2, 6> J;
    J.leftCols<3>() = A_w;
    J.rightCols<3>() = -A_w * so3::hat(RP_bi);
    poseJacobian(J, x_i, jacobians[0]);
  }
  if (jacobians[1] != nullptr) {
    Eigen::Matrix<double, 2, 6> J;
    J.leftCols<3>() = -A_w;
    J.rightCols<3>() = A_w * so3::hat(u);
    poseJacobian(J, x_j, jacobians[1]);
  }
  if (extrinsic_ >= 0 && jacobians[extrinsic_] != nullptr) {
    const Eigen::Matrix<double, 2, 3> A_c = A * R_b_c.transpose();
    Eigen::Matrix<double, 2, 6> J;
    J.leftCols<3>() = A_c * (R_ji - Matrix3d::Identity());
    J.rightCols<3>() = A_c * (so3::hat(q) - R_ji * so3::hat(c_rot));
    poseJacobian(J, parameters[extrinsic_], jacobians[extrinsic_]);
  }
  auto set2 = [](double* out, const Vector2d& value) {
    out[0] = value[0];
    out[1] = value[1];
  };
  if (jacobians[feature_] != nullptr) set2(jacobians[feature_], -A_ci * m_i / (lambda * lambda));
  const Vector2d de_ddt_i = -A_ci * Vector3d(anchor_.velocity.x(), anchor_.velocity.y(), 0.0) / lambda;
  const Vector2d de_ddt_j = sqrt_information_ * observer_.velocity;
  if (dt_i_ >= 0 && dt_i_ == dt_j_) {
    if (jacobians[dt_i_] != nullptr) set2(jacobians[dt_i_], de_ddt_i + de_ddt_j);
  } else {
    if (dt_i_ >= 0 && jacobians[dt_i_] != nullptr) set2(jacobians[dt_i_], de_ddt_i);
    if (dt_j_ >= 0 && jacobians[dt_j_] != nullptr) set2(jacobians[dt_j_], de_ddt_j);
  }
  return true;
}

}  // namespace vilog::camera
