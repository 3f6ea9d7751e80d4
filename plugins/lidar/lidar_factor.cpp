#include "lidar_factor.h"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "vilog/manifold.h"
#include "vilog/so3.h"
#include "vilog/state_names.h"

namespace vilog::lidar {
namespace {

std::string pairText(const LidarPlaneFactor::Correspondence& c) {
  return "lidar factor (keyframe " + std::to_string(c.i) + " against keyframe " +
         std::to_string(c.j) + ")";
}

bool usesSpeedBias(const LidarPlaneFactor::Correspondence& c,
                   const LidarPlaneFactor::Calibration& calib) {
  return calib.dt_block.has_value() || calib.dt_s != c.dt0_i || calib.dt_s != c.dt0_j;
}

std::vector<std::string> blockNames(const LidarPlaneFactor::Correspondence& c,
                                    const LidarPlaneFactor::Calibration& calib) {
  std::vector<std::string> names{state_names::navPose(c.i), state_names::navPose(c.j)};
  if (usesSpeedBias(c, calib)) {
    names.push_back(state_names::navSpeedBias(c.i));
    names.push_back(state_names::navSpeedBias(c.j));
  }
  if (calib.extrinsic_block) names.push_back(*calib.extrinsic_block);
  if (calib.dt_block) names.push_back(*calib.dt_block);
  return names;
}

const LidarPlaneFactor::Correspondence& validated(const LidarPlaneFactor::Correspondence& c) {
  if (c.i == c.j) throw std::invalid_argument(pairText(c) + ": a keyframe against itself");
  if (!c.p_li.allFinite() || !c.n_lj.allFinite() || !std::isfinite(c.d_lj) ||
      !c.omega_meas_i.allFinite() || !c.omega_meas_j.allFinite() || !std::isfinite(c.dt0_i) ||
      !std::isfinite(c.dt0_j)) {
    throw std::invalid_argument(pairText(c) + ": non-finite point, plane, rate or offset");
  }
  if (!(c.n_lj.norm() > 1e-9)) throw std::invalid_argument(pairText(c) + ": zero plane normal");
  if (!(c.weight > 0.0) || !std::isfinite(c.weight)) {
    throw std::invalid_argument(pairText(c) + ": weight must be > 0 and finite");
  }
  return c;
}

// Maps a tangent Jacobian (1 × 6) of a kPose block to the ambient one (1 × 7).
void poseJacobian(const Eigen::Matrix<double, 1, 6>& J_tangent, const double* x, double* out) {
  Eigen::Matrix<double, 6, 7, Eigen::RowMajor> minus_jacobian;
  PoseManifold().minusJacobian(x, minus_jacobian.data());
  Eigen::Map<Eigen::Matrix<double, 1, 7>> J_ambient(out);
  J_ambient = J_tangent * minus_jacobian;
}

}  // namespace

LidarPlaneFactor::LidarPlaneFactor(const Correspondence& correspondence,
                                   const Calibration& calibration)
    : Factor(modality::kLidar, correspondence.i, 1,
             blockNames(validated(correspondence), calibration)),
      c_(correspondence),
      calib_(calibration) {
  if (!calib_.T_b_l.p.allFinite() || !calib_.T_b_l.q.coeffs().allFinite() ||
      !(calib_.T_b_l.q.norm() > 0.5) || !std::isfinite(calib_.dt_s)) {
    throw std::invalid_argument(pairText(c_) + ": non-finite constant T_b_l or dt");
  }
  c_.n_lj.normalize();
  calib_.T_b_l.q.normalize();
  int next = 2;
  if (usesSpeedBias(c_, calib_)) {
    speed_bias_i_ = next++;
    speed_bias_j_ = next++;
  }
  if (calib_.extrinsic_block) extrinsic_ = next++;
  if (calib_.dt_block) dt_ = next++;
}

bool LidarPlaneFactor::evaluate(const double* const* parameters, double* residuals,
                                double** jacobians) const {
  using Eigen::Matrix3d;
  using Eigen::Vector3d;
  const double* x_i = parameters[0];
  const double* x_j = parameters[1];
  const Vector3d p_i(x_i[0], x_i[1], x_i[2]);
  const Vector3d p_j(x_j[0], x_j[1], x_j[2]);
  const Matrix3d R_i = Eigen::Quaterniond(x_i[6], x_i[3], x_i[4], x_i[5]).normalized().toRotationMatrix();
  const Matrix3d R_j = Eigen::Quaterniond(x_j[6], x_j[3], x_j[4], x_j[5]).normalized().toRotationMatrix();

  Vector3d v_i = Vector3d::Zero(), v_j = Vector3d::Zero();
  Vector3d bg_i = Vector3d::Zero(), bg_j = Vector3d::Zero();
  if (speed_bias_i_ >= 0) {
    v_i = Eigen::Map<const Vector3d>(parameters[speed_bias_i_]);
    bg_i = Eigen::Map<const Vector3d>(parameters[speed_bias_i_] + 6);
    v_j = Eigen::Map<const Vector3d>(parameters[speed_bias_j_]);
    bg_j = Eigen::Map<const Vector3d>(parameters[speed_bias_j_] + 6);
  }
  Vector3d p_b_l = calib_.T_b_l.p;
  Matrix3d R_b_l = calib_.T_b_l.q.toRotationMatrix();
  if (extrinsic_ >= 0) {
    const double* e = parameters[extrinsic_];
    p_b_l = Vector3d(e[0], e[1], e[2]);
    R_b_l = Eigen::Quaterniond(e[6], e[3], e[4], e[5]).normalized().toRotationMatrix();
  }
  const double dt = dt_ >= 0 ? parameters[dt_][0] : calib_.dt_s;
  const double delta_i = dt - c_.dt0_i;
  const double delta_j = dt - c_.dt0_j;

  // The keyframe poses moved to the sweeps' starts (eq. 13).
  const Vector3d omega_i = c_.omega_meas_i - bg_i;
  const Vector3d omega_j = c_.omega_meas_j - bg_j;
  const Vector3d theta_i = omega_i * delta_i;
  const Vector3d theta_j = omega_j * delta_j;
  const Matrix3d Rt_i = R_i * so3::exp(theta_i).toRotationMatrix();
  const Matrix3d Rt_j = R_j * so3::exp(theta_j).toRotationMatrix();
  const Vector3d pt_i = p_i + v_i * delta_i;
  const Vector3d pt_j = p_j + v_j * delta_j;

  const Vector3d l_rot = R_b_l * c_.p_li;
  const Vector3d a = l_rot + p_b_l;
  const Vector3d Ra = Rt_i * a;
  const Vector3d p_w = Ra + pt_i;
  const Vector3d u = p_w - pt_j;
  const Vector3d p_bj = Rt_j.transpose() * u;
  const Vector3d q = p_bj - p_b_l;
  const Vector3d p_lj = R_b_l.transpose() * q;
  const double e = c_.weight * (c_.n_lj.dot(p_lj) + c_.d_lj);
  if (!std::isfinite(e)) return false;
  residuals[0] = e;
  if (jacobians == nullptr) return true;

  const Vector3d g = c_.weight * (R_b_l * c_.n_lj);  // ∂e/∂p_bj
  const Vector3d h = Rt_j * g;                        // ∂e/∂p_w

  if (jacobians[0] != nullptr) {
    Eigen::Matrix<double, 1, 6> J;
    J.leftCols<3>() = h.transpose();
    J.rightCols<3>() = -h.transpose() * so3::hat(Ra);
    poseJacobian(J, x_i, jacobians[0]);
  }
  if (jacobians[1] != nullptr) {
    Eigen::Matrix<double, 1, 6> J;
    J.leftCols<3>() = -h.transpose();
    J.rightCols<3>() = h.transpose() * so3::hat(u);
    poseJacobian(J, x_j, jacobians[1]);
  }
  if (speed_bias_i_ >= 0 && jacobians[speed_bias_i_] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 1, 9>> J(jacobians[speed_bias_i_]);
    J.setZero();
    J.segment<3>(0) = delta_i * h.transpose();
    J.segment<3>(6) =
        delta_i * h.transpose() * Rt_i * so3::hat(a) * so3::rightJacobian(theta_i);
  }
  if (speed_bias_j_ >= 0 && jacobians[speed_bias_j_] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 1, 9>> J(jacobians[speed_bias_j_]);
    J.setZero();
    J.segment<3>(0) = -delta_j * h.transpose();
    J.segment<3>(6) = -delta_j * g.transpose() * so3::hat(p_bj) * so3::rightJacobian(theta_j);
  }
  if (extrinsic_ >= 0 && jacobians[extrinsic_] != nullptr) {
    const Matrix3d R_ji = Rt_j.transpose() * Rt_i;
    Eigen::Matrix<double, 1, 6> J;
    J.leftCols<3>() = g.transpose() * (R_ji - Matrix3d::Identity());
    J.rightCols<3>() = g.transpose() * (so3::hat(q) - R_ji * so3::hat(l_rot));
    poseJacobian(J, parameters[extrinsic_], jacobians[extrinsic_]);
  }
  if (dt_ >= 0 && jacobians[dt_] != nullptr) {
    jacobians[dt_][0] = h.dot(v_i - v_j - Rt_i * so3::hat(a) * omega_i) +
                        g.dot(so3::hat(p_bj) * omega_j);
  }
  return true;
}

}  // namespace vilog::lidar
