#include "preintegration.h"

#include <cmath>

#include "vilog/constants.h"
#include "vilog/so3.h"

namespace vilog::imu {
namespace {

// Error-state indices.
constexpr int kTheta = 0;
constexpr int kVel = 3;
constexpr int kPos = 6;
constexpr int kBa = 9;
constexpr int kBg = 12;

}  // namespace

Preintegration::Preintegration(const ImuNoise& noise, const Eigen::Vector3d& bias_accel,
                               const Eigen::Vector3d& bias_gyro, bool with_covariance)
    : noise_(noise), with_covariance_(with_covariance), bias_accel_(bias_accel),
      bias_gyro_(bias_gyro) {}

void Preintegration::reset() {
  sum_dt_ = 0.0;
  dq_.setIdentity();
  dv_.setZero();
  dp_.setZero();
  jacobian_.setIdentity();
  covariance_.setZero();
}

void Preintegration::integrate(double dt, const Eigen::Vector3d& gyro0,
                               const Eigen::Vector3d& accel0, const Eigen::Vector3d& gyro1,
                               const Eigen::Vector3d& accel1) {
  intervals_.push_back(Interval{dt, gyro0, accel0, gyro1, accel1});
  propagate(intervals_.back());
}

void Preintegration::reintegrate(const Eigen::Vector3d& bias_accel,
                                 const Eigen::Vector3d& bias_gyro) {
  bias_accel_ = bias_accel;
  bias_gyro_ = bias_gyro;
  reset();
  for (const Interval& interval : intervals_) propagate(interval);
}

Preintegration::Step Preintegration::step(const Interval& in) const {
  const double dt = in.dt;
  Step s;
  const Eigen::Vector3d omega = 0.5 * (in.gyro0 + in.gyro1) - bias_gyro_;
  s.theta = omega * dt;
  s.dq_step = so3::exp(s.theta);
  s.R_k = dq_.toRotationMatrix();
  s.dq_next = (dq_ * s.dq_step).normalized();
  s.R_k1 = s.dq_next.toRotationMatrix();
  s.a0 = in.accel0 - bias_accel_;
  s.a1 = in.accel1 - bias_accel_;
  s.a_mid = 0.5 * (s.R_k * s.a0 + s.R_k1 * s.a1);
  s.half_dt2 = 0.5 * dt * dt;
  return s;
}

void Preintegration::propagate(const Interval& in) {
  const double dt = in.dt;
  if (dt <= 0.0) return;
  using Eigen::Matrix3d;
  using Eigen::Vector3d;
  const Step st = step(in);
  const Vector3d& theta = st.theta;
  const Eigen::Quaterniond& dq_step = st.dq_step;
  const Matrix3d& R_k = st.R_k;
  const Matrix3d& R_k1 = st.R_k1;
  const Vector3d& a0 = st.a0;
  const Vector3d& a1 = st.a1;
  const Vector3d& a_mid = st.a_mid;
  const double half_dt2 = st.half_dt2;
  if (!with_covariance_) {
    dp_ += dv_ * dt + a_mid * half_dt2;
    dv_ += a_mid * dt;
    dq_ = st.dq_next;
    sum_dt_ += dt;
    return;
  }

  // Linearised error propagation: x' = F x + G n, n = [n_g, n_a, w_ba, w_bg].
  const Matrix3d dR_t = dq_step.toRotationMatrix().transpose();
  const Matrix3d Jr = so3::rightJacobian(theta);
  const Matrix3d a1_hat = so3::hat(a1);
  const Matrix3d da_dtheta = -0.5 * (R_k * so3::hat(a0) + R_k1 * a1_hat * dR_t);
  const Matrix3d da_dba = -0.5 * (R_k + R_k1);
  const Matrix3d da_dbg = 0.5 * R_k1 * a1_hat * Jr * dt;

  // F = I except in the rows of δθ, δv, δp (3 × 3 blocks below; F_pv = I dt): F is applied
  // block by block, never as a dense 15 × 15 product.
  const Matrix3d F_tt = dR_t, F_tg = -Jr * dt;
  const Matrix3d F_vt = da_dtheta * dt, F_va = da_dba * dt, F_vg = da_dbg * dt;
  const Matrix3d F_pt = da_dtheta * half_dt2;
  const Matrix3d F_pa = da_dba * half_dt2, F_pg = da_dbg * half_dt2;

  // The mid-point average of the gyro (and of the rotated specific force) over the interval
  // is taken as one white-noise sample of variance σ²/Δt: summed over the intervals this gives
  // the continuous-time variance σ² Δt_ij (treating the two end samples as independent would
  // halve it). Noise n = [n_g, n_a, w_ba, w_bg] enters through G (blocks below).
  const Matrix3d da_dng = -0.5 * R_k1 * a1_hat * Jr * dt;
  const Matrix3d da_dna = 0.5 * (R_k + R_k1);
  const double sg = noise_.gyroscope_noise_density, sa = noise_.accelerometer_noise_density;
  const double rg = noise_.gyroscope_random_walk, ra = noise_.accelerometer_random_walk;
  const double qg = sg * sg / dt, qa = sa * sa / dt, qba = ra * ra * dt, qbg = rg * rg * dt;
  Eigen::Matrix<double, 9, 3> Gg, Ga;  // rows δθ, δv, δp of the gyro and accel noise columns
  Gg << Jr * dt, da_dng * dt, da_dng * half_dt2;
  Ga << Matrix3d::Zero(), da_dna * dt, da_dna * half_dt2;

  // Covariance P' = F P Fᵀ + G Q Gᵀ. F leaves the bias rows alone, so with A the rows δθ, δv,
  // δp of F P (9 × 15): P'[0:9, 9:15] = A[:, 9:15], the bias block keeps P's (plus the random
  // walk), and P'[0:9, 0:9] = A F[0:9, :]ᵀ, computed by column blocks.
  const Eigen::Matrix<double, 15, 15>& P = covariance_;
  Eigen::Matrix<double, 9, 15> A;
  A.middleRows<3>(kTheta).noalias() = F_tt * P.middleRows<3>(kTheta);
  A.middleRows<3>(kTheta).noalias() += F_tg * P.middleRows<3>(kBg);
  A.middleRows<3>(kVel) = P.middleRows<3>(kVel);
  A.middleRows<3>(kVel).noalias() += F_vt * P.middleRows<3>(kTheta);
  A.middleRows<3>(kVel).noalias() += F_va * P.middleRows<3>(kBa);
  A.middleRows<3>(kVel).noalias() += F_vg * P.middleRows<3>(kBg);
  A.middleRows<3>(kPos) = P.middleRows<3>(kPos) + dt * P.middleRows<3>(kVel);
  A.middleRows<3>(kPos).noalias() += F_pt * P.middleRows<3>(kTheta);
  A.middleRows<3>(kPos).noalias() += F_pa * P.middleRows<3>(kBa);
  A.middleRows<3>(kPos).noalias() += F_pg * P.middleRows<3>(kBg);
  Eigen::Matrix<double, 9, 9> B;
  B.middleCols<3>(kTheta).noalias() = A.middleCols<3>(kTheta) * F_tt.transpose();
  B.middleCols<3>(kTheta).noalias() += A.middleCols<3>(kBg) * F_tg.transpose();
  B.middleCols<3>(kVel) = A.middleCols<3>(kVel);
  B.middleCols<3>(kVel).noalias() += A.middleCols<3>(kTheta) * F_vt.transpose();
  B.middleCols<3>(kVel).noalias() += A.middleCols<3>(kBa) * F_va.transpose();
  B.middleCols<3>(kVel).noalias() += A.middleCols<3>(kBg) * F_vg.transpose();
  B.middleCols<3>(kPos) = A.middleCols<3>(kPos) + dt * A.middleCols<3>(kVel);
  B.middleCols<3>(kPos).noalias() += A.middleCols<3>(kTheta) * F_pt.transpose();
  B.middleCols<3>(kPos).noalias() += A.middleCols<3>(kBa) * F_pa.transpose();
  B.middleCols<3>(kPos).noalias() += A.middleCols<3>(kBg) * F_pg.transpose();
  B.noalias() += qg * Gg * Gg.transpose();
  B.noalias() += qa * Ga * Ga.transpose();
  covariance_.topLeftCorner<9, 9>() = 0.5 * (B + B.transpose());  // symmetric to rounding
  covariance_.topRightCorner<9, 6>() = A.rightCols<6>();
  covariance_.bottomLeftCorner<6, 9>() = A.rightCols<6>().transpose();
  covariance_.block<3, 3>(kBa, kBa).diagonal().array() += qba;
  covariance_.block<3, 3>(kBg, kBg).diagonal().array() += qbg;

  // Jacobian J' = F J. The bias rows of J stay [0 I] (F leaves them alone, J starts at I), so
  // F's bias columns just add F's own blocks into the bias columns of J.
  Eigen::Matrix<double, 3, 15> J_t, J_v, J_p;
  J_t.noalias() = F_tt * jacobian_.middleRows<3>(kTheta);
  J_t.middleCols<3>(kBg) += F_tg;
  J_v = jacobian_.middleRows<3>(kVel);
  J_v.noalias() += F_vt * jacobian_.middleRows<3>(kTheta);
  J_v.middleCols<3>(kBa) += F_va;
  J_v.middleCols<3>(kBg) += F_vg;
  J_p = jacobian_.middleRows<3>(kPos) + dt * jacobian_.middleRows<3>(kVel);
  J_p.noalias() += F_pt * jacobian_.middleRows<3>(kTheta);
  J_p.middleCols<3>(kBa) += F_pa;
  J_p.middleCols<3>(kBg) += F_pg;
  jacobian_.middleRows<3>(kTheta) = J_t;
  jacobian_.middleRows<3>(kVel) = J_v;
  jacobian_.middleRows<3>(kPos) = J_p;

  dp_ += dv_ * dt + a_mid * half_dt2;
  dv_ += a_mid * dt;
  dq_ = st.dq_next;
  sum_dt_ += dt;
}

Eigen::Quaterniond Preintegration::correctedDeltaQ(const Eigen::Vector3d& bias_gyro) const {
  return (dq_ * so3::exp(dqDbg() * (bias_gyro - bias_gyro_))).normalized();
}

Eigen::Vector3d Preintegration::correctedDeltaV(const Eigen::Vector3d& bias_accel,
                                                const Eigen::Vector3d& bias_gyro) const {
  return dv_ + dvDba() * (bias_accel - bias_accel_) + dvDbg() * (bias_gyro - bias_gyro_);
}

Eigen::Vector3d Preintegration::correctedDeltaP(const Eigen::Vector3d& bias_accel,
                                                const Eigen::Vector3d& bias_gyro) const {
  return dp_ + dpDba() * (bias_accel - bias_accel_) + dpDbg() * (bias_gyro - bias_gyro_);
}

bool Preintegration::biasMovedBeyond(const Eigen::Vector3d& bias_accel,
                                     const Eigen::Vector3d& bias_gyro, double accel_threshold,
                                     double gyro_threshold) const {
  return (bias_accel - bias_accel_).cwiseAbs().maxCoeff() > accel_threshold ||
         (bias_gyro - bias_gyro_).cwiseAbs().maxCoeff() > gyro_threshold;
}

NavState Preintegration::predict(const NavState& s) const {
  return predictFrom(s, sum_dt_, dq_, dv_, dp_);
}

NavState Preintegration::predictThrough(const NavState& s, double dt,
                                        const Eigen::Vector3d& gyro0,
                                        const Eigen::Vector3d& accel0,
                                        const Eigen::Vector3d& gyro1,
                                        const Eigen::Vector3d& accel1) const {
  if (with_covariance_) {
    Preintegration longer = *this;
    longer.integrate(dt, gyro0, accel0, gyro1, accel1);
    return longer.predict(s);
  }
  if (dt <= 0.0) return predict(s);  // as propagate() skips such an interval
  // The deltas-only branch of propagate(), on local deltas (the same operations in the same
  // order: the same numbers).
  const Step st = step(Interval{dt, gyro0, accel0, gyro1, accel1});
  const Eigen::Vector3d dp = dp_ + (dv_ * dt + st.a_mid * st.half_dt2);
  const Eigen::Vector3d dv = dv_ + st.a_mid * dt;
  return predictFrom(s, sum_dt_ + dt, st.dq_next, dv, dp);
}

NavState Preintegration::predictFrom(const NavState& s, double sum_dt,
                                     const Eigen::Quaterniond& dq_raw,
                                     const Eigen::Vector3d& dv_raw,
                                     const Eigen::Vector3d& dp_raw) const {
  const Eigen::Vector3d g_w(0.0, 0.0, kGravity);
  const double T = sum_dt;
  const Eigen::Vector3d dba = s.bias_accel - bias_accel_, dbg = s.bias_gyro - bias_gyro_;
  NavState out = s;
  const Eigen::Quaterniond dq = (dq_raw * so3::exp(dqDbg() * dbg)).normalized();
  const Eigen::Vector3d dv = dv_raw + dvDba() * dba + dvDbg() * dbg;
  const Eigen::Vector3d dp = dp_raw + dpDba() * dba + dpDbg() * dbg;
  out.q_w_b = (s.q_w_b * dq).normalized();
  out.v_w = s.v_w - g_w * T + s.q_w_b * dv;
  out.p_w_b = s.p_w_b + s.v_w * T - 0.5 * g_w * T * T + s.q_w_b * dp;
  return out;
}

PreintegratedDelta Preintegration::toDelta(Timestamp t0, Timestamp t1) const {
  PreintegratedDelta d;
  d.t0 = t0;
  d.t1 = t1;
  d.dq = dq_;
  d.dv = dv_;
  d.dp = dp_;
  d.bias_accel = bias_accel_;
  d.bias_gyro = bias_gyro_;
  d.dq_dbg = dqDbg();
  d.dv_dba = dvDba();
  d.dv_dbg = dvDbg();
  d.dp_dba = dpDba();
  d.dp_dbg = dpDbg();
  d.covariance = covariance_;
  return d;
}

}  // namespace vilog::imu
