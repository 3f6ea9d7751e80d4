#include "imu_factor.h"

#include <stdexcept>

#include <Eigen/Cholesky>

#include "vilog/constants.h"
#include "vilog/manifold.h"
#include "vilog/so3.h"
#include "vilog/state_names.h"

namespace vilog::imu {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;
using Mat15x6 = Eigen::Matrix<double, 15, 6>;
using Mat15x9 = Eigen::Matrix<double, 15, 9>;
using RowMajor15x7 = Eigen::Map<Eigen::Matrix<double, 15, 7, Eigen::RowMajor>>;
using RowMajor15x9 = Eigen::Map<Eigen::Matrix<double, 15, 9, Eigen::RowMajor>>;

Eigen::Quaterniond quat(const double* pose) {
  return Eigen::Quaterniond(pose[6], pose[3], pose[4], pose[5]).normalized();
}

// The ambient Jacobian of a pose block from its tangent one: J_tan · MinusJacobian(x).
void poseJacobian(const Mat15x6& J_tangent, const double* pose, double* out) {
  Eigen::Matrix<double, 6, 7, Eigen::RowMajor> minus;
  PoseManifold().minusJacobian(pose, minus.data());
  RowMajor15x7 J(out);
  J = J_tangent * minus;
}

std::vector<std::string> navBlocks(KeyframeId i, KeyframeId j) {
  return {state_names::navPose(i), state_names::navSpeedBias(i), state_names::navPose(j),
          state_names::navSpeedBias(j)};
}

}  // namespace

ImuFactor::ImuFactor(KeyframeId i, KeyframeId j, const Preintegration& preintegration)
    : Factor(modality::kImu, j, 15, navBlocks(i, j)), i_(i), j_(j), pre_(preintegration) {
  const Eigen::LLT<Eigen::Matrix<double, 15, 15>> llt(pre_.covariance());
  if (pre_.deltaTime() <= 0.0 || llt.info() != Eigen::Success) {
    throw std::invalid_argument("ImuFactor " + std::to_string(i) + "→" + std::to_string(j) +
                                ": the pre-integration covariance is not positive definite");
  }
  sqrt_information_ = llt.matrixL().solve(Eigen::Matrix<double, 15, 15>::Identity());
}

bool ImuFactor::evaluate(const double* const* parameters, double* residuals,
                         double** jacobians) const {
  const double* pose_i = parameters[0];
  const double* sb_i = parameters[1];
  const double* pose_j = parameters[2];
  const double* sb_j = parameters[3];
  const Vec3 p_i(pose_i), p_j(pose_j);
  const Eigen::Quaterniond q_i = quat(pose_i), q_j = quat(pose_j);
  const Vec3 v_i(sb_i), ba_i(sb_i + 3), bg_i(sb_i + 6);
  const Vec3 v_j(sb_j), ba_j(sb_j + 3), bg_j(sb_j + 6);
  const Vec3 g_w(0.0, 0.0, kGravity);
  const double T = pre_.deltaTime();

  const Vec3 dbg = bg_i - pre_.biasGyro();
  const Vec3 dba = ba_i - pre_.biasAccel();
  const Vec3 c = pre_.dqDbg() * dbg;
  const Eigen::Quaterniond dq = pre_.deltaQ() * so3::exp(c);
  const Vec3 dv = pre_.deltaV() + pre_.dvDba() * dba + pre_.dvDbg() * dbg;
  const Vec3 dp = pre_.deltaP() + pre_.dpDba() * dba + pre_.dpDbg() * dbg;

  const Mat3 R_i_t = q_i.toRotationMatrix().transpose();
  const Mat3 R_j_t = q_j.toRotationMatrix().transpose();
  const Eigen::Quaterniond E = (dq.conjugate() * q_i.conjugate() * q_j).normalized();
  const Vec3 u_v = v_j - v_i + g_w * T;
  const Vec3 u_p = p_j - p_i - v_i * T + 0.5 * g_w * T * T;

  Eigen::Matrix<double, 15, 1> r;
  r.segment<3>(0) = so3::log(E);
  r.segment<3>(3) = R_i_t * u_v - dv;
  r.segment<3>(6) = R_i_t * u_p - dp;
  r.segment<3>(9) = ba_j - ba_i;
  r.segment<3>(12) = bg_j - bg_i;
  const Vec3 r_theta = r.segment<3>(0);
  Eigen::Map<Eigen::Matrix<double, 15, 1>> e(residuals);
  e = sqrt_information_ * r;
  if (jacobians == nullptr) return true;

  const Mat3 Jr_inv = so3::rightJacobianInverse(r_theta);
  // S · J block by block: each tangent Jacobian J has a few non-zero 3 × 3 blocks (rows of the
  // residual blocks θ, v, p, b_a, b_g), so S · J = Σ S.col-block(row of the block) · block.
  const auto S = [&](int row) { return sqrt_information_.middleCols<3>(row); };
  if (jacobians[0] != nullptr) {  // pose i: [δp, δθ]
    Mat15x6 SJ;
    SJ.leftCols<3>().noalias() = S(6).lazyProduct(-R_i_t);
    SJ.rightCols<3>().noalias() = S(0).lazyProduct(-Jr_inv * R_j_t);
    SJ.rightCols<3>().noalias() += S(3).lazyProduct(R_i_t * so3::hat(u_v));
    SJ.rightCols<3>().noalias() += S(6).lazyProduct(R_i_t * so3::hat(u_p));
    poseJacobian(SJ, pose_i, jacobians[0]);
  }
  if (jacobians[1] != nullptr) {  // speed_bias i: [v, b_a, b_g]
    Mat15x9 SJ;
    const Mat3 J_t_bg = -Jr_inv * E.toRotationMatrix().transpose() * so3::rightJacobian(c) *
                        pre_.dqDbg();
    SJ.middleCols<3>(0).noalias() = S(3).lazyProduct(-R_i_t);
    SJ.middleCols<3>(0).noalias() += S(6).lazyProduct(-R_i_t * T);
    SJ.middleCols<3>(3).noalias() = S(3).lazyProduct(-pre_.dvDba());
    SJ.middleCols<3>(3).noalias() += S(6).lazyProduct(-pre_.dpDba());
    SJ.middleCols<3>(3) -= S(9);
    SJ.middleCols<3>(6).noalias() = S(0).lazyProduct(J_t_bg);
    SJ.middleCols<3>(6).noalias() += S(3).lazyProduct(-pre_.dvDbg());
    SJ.middleCols<3>(6).noalias() += S(6).lazyProduct(-pre_.dpDbg());
    SJ.middleCols<3>(6) -= S(12);
    RowMajor15x9 out(jacobians[1]);
    out = SJ;
  }
  if (jacobians[2] != nullptr) {  // pose j
    Mat15x6 SJ;
    SJ.leftCols<3>().noalias() = S(6).lazyProduct(R_i_t);
    SJ.rightCols<3>().noalias() = S(0).lazyProduct(Jr_inv * R_j_t);
    poseJacobian(SJ, pose_j, jacobians[2]);
  }
  if (jacobians[3] != nullptr) {  // speed_bias j
    Mat15x9 SJ;
    SJ.middleCols<3>(0).noalias() = S(3).lazyProduct(R_i_t);
    SJ.middleCols<3>(3) = S(9);
    SJ.middleCols<3>(6) = S(12);
    RowMajor15x9 out(jacobians[3]);
    out = SJ;
  }
  return true;
}

ImuPriorFactor::ImuPriorFactor(KeyframeId k, const NavState& mean, const Sigmas& s)
    : Factor(modality::kPrior, k, 15, {state_names::navPose(k), state_names::navSpeedBias(k)}),
      mean_(mean) {
  inv_sigma_ << Vec3::Constant(1.0 / s.position_m), 1.0 / s.roll_pitch_rad,
      1.0 / s.roll_pitch_rad, 1.0 / s.yaw_rad, Vec3::Constant(1.0 / s.velocity_mps),
      Vec3::Constant(1.0 / s.bias_accel), Vec3::Constant(1.0 / s.bias_gyro);
}

bool ImuPriorFactor::evaluate(const double* const* parameters, double* residuals,
                              double** jacobians) const {
  const double* pose = parameters[0];
  const double* sb = parameters[1];
  const Eigen::Quaterniond q = quat(pose);
  Eigen::Matrix<double, 15, 1> r;
  r.segment<3>(0) = Vec3(pose) - mean_.p_w_b;
  r.segment<3>(3) = so3::log(q * mean_.q_w_b.conjugate());
  r.segment<3>(6) = Vec3(sb) - mean_.v_w;
  r.segment<3>(9) = Vec3(sb + 3) - mean_.bias_accel;
  r.segment<3>(12) = Vec3(sb + 6) - mean_.bias_gyro;
  Eigen::Map<Eigen::Matrix<double, 15, 1>> e(residuals);
  e = inv_sigma_.cwiseProduct(r);
  if (jacobians == nullptr) return true;
  if (jacobians[0] != nullptr) {
    Mat15x6 J = Mat15x6::Zero();
    J.block<3, 3>(0, 0).setIdentity();
    J.block<3, 3>(3, 3) = so3::leftJacobianInverse(r.segment<3>(3));
    poseJacobian(inv_sigma_.asDiagonal() * J, pose, jacobians[0]);
  }
  if (jacobians[1] != nullptr) {
    Mat15x9 J = Mat15x9::Zero();
    J.block<9, 9>(6, 0).setIdentity();
    RowMajor15x9 out(jacobians[1]);
    out = inv_sigma_.asDiagonal() * J;
  }
  return true;
}

}  // namespace vilog::imu
