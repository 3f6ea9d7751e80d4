#pragma once
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "imu_noise.h"
#include "vilog/services/imu_propagation.h"
#include "vilog/time.h"

namespace vilog::imu {

/// A navigation state: pose, velocity and biases at one instant (world frame w = ENU or the
/// gravity-aligned frame of the initialisation).
struct NavState {
  Eigen::Vector3d p_w_b = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_w_b = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_accel = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_gyro = Eigen::Vector3d::Zero();
};

/// On-manifold IMU pre-integration between two keyframes i and j (eq. 4–5 of the paper; the
/// Forster et al. / VINS-Mono formulation), by mid-point integration of consecutive samples.
///
/// With the accelerometer measuring f_b = R_w_bᵀ (a_w + g^w), g^w = [0, 0, kGravity], and
/// biases b_a, b_g held at the linearisation point:
///   ΔR_{k+1} = ΔR_k Exp(ω̄ Δt),     ω̄ = ½(ω_k + ω_{k+1}) − b_g
///   ā        = ½(ΔR_k (f_k − b_a) + ΔR_{k+1} (f_{k+1} − b_a))
///   Δp_{k+1} = Δp_k + Δv_k Δt + ½ ā Δt²,   Δv_{k+1} = Δv_k + ā Δt
/// so that R_j = R_i ΔR, v_j = v_i − g^w Δt_ij + R_i Δv, p_j = p_i + v_i Δt_ij − ½ g^w Δt_ij² + R_i Δp.
///
/// The error state is [δθ, δv, δp, δb_a, δb_g] with the rotation error on the right of the
/// delta (ΔR_true = ΔR Exp(δθ)). Its 15 × 15 covariance is propagated with the discrete
/// noises of the continuous densities (white noise variance σ²/Δt per interval, bias random
/// walk variance σ_rw² Δt), and the full 15 × 15 Jacobian of the deltas with respect to the
/// linearisation biases (first-order bias correction, Forster eq. 44) is propagated with it.
/// The intervals are kept so that the deltas can be re-integrated at new biases.
class Preintegration {
 public:
  /// Starts an empty pre-integration (Δt = 0, identity deltas) at the given biases. With
  /// `with_covariance` false only the deltas are integrated (no covariance, no bias
  /// Jacobians: both stay at their initial values), for propagation, about 20 times faster.
  Preintegration(const ImuNoise& noise, const Eigen::Vector3d& bias_accel,
                 const Eigen::Vector3d& bias_gyro, bool with_covariance = true);

  /// Adds one interval of `dt` seconds (>= 0) between two consecutive readings (gyro rad/s,
  /// specific force m/s², in the body frame).
  void integrate(double dt, const Eigen::Vector3d& gyro0, const Eigen::Vector3d& accel0,
                 const Eigen::Vector3d& gyro1, const Eigen::Vector3d& accel1);

  /// Integrates again every interval added so far at new linearisation biases.
  void reintegrate(const Eigen::Vector3d& bias_accel, const Eigen::Vector3d& bias_gyro);

  /// Δt_ij, s.
  double deltaTime() const { return sum_dt_; }
  const Eigen::Quaterniond& deltaQ() const { return dq_; }
  const Eigen::Vector3d& deltaV() const { return dv_; }
  const Eigen::Vector3d& deltaP() const { return dp_; }
  const Eigen::Vector3d& biasAccel() const { return bias_accel_; }
  const Eigen::Vector3d& biasGyro() const { return bias_gyro_; }
  /// Covariance of [δθ, δv, δp, δb_a, δb_g].
  const Eigen::Matrix<double, 15, 15>& covariance() const { return covariance_; }
  /// ∂[δθ, δv, δp, δb_a, δb_g]/∂[δ..] over the whole interval; the bias columns (9..14) of
  /// the first nine rows are the bias Jacobians.
  const Eigen::Matrix<double, 15, 15>& jacobian() const { return jacobian_; }
  Eigen::Matrix3d dqDbg() const { return jacobian_.block<3, 3>(0, 12); }
  Eigen::Matrix3d dvDba() const { return jacobian_.block<3, 3>(3, 9); }
  Eigen::Matrix3d dvDbg() const { return jacobian_.block<3, 3>(3, 12); }
  Eigen::Matrix3d dpDba() const { return jacobian_.block<3, 3>(6, 9); }
  Eigen::Matrix3d dpDbg() const { return jacobian_.block<3, 3>(6, 12); }
  /// Number of intervals integrated.
  int intervals() const { return static_cast<int>(intervals_.size()); }

  /// The deltas corrected to first order for biases (b_a, b_g) other than the linearisation
  /// point: ΔR Exp(∂ΔR/∂b_g δb_g), Δv + ∂Δv/∂b_a δb_a + ∂Δv/∂b_g δb_g, likewise Δp.
  Eigen::Quaterniond correctedDeltaQ(const Eigen::Vector3d& bias_gyro) const;
  Eigen::Vector3d correctedDeltaV(const Eigen::Vector3d& bias_accel,
                                  const Eigen::Vector3d& bias_gyro) const;
  Eigen::Vector3d correctedDeltaP(const Eigen::Vector3d& bias_accel,
                                  const Eigen::Vector3d& bias_gyro) const;

  /// True when a bias differs from the linearisation point by more than its threshold (the
  /// largest component, m/s² and rad/s): the first-order correction is then not trusted and
  /// the deltas should be re-integrated.
  bool biasMovedBeyond(const Eigen::Vector3d& bias_accel, const Eigen::Vector3d& bias_gyro,
                       double accel_threshold, double gyro_threshold) const;

  /// The state at j from the state at i (biases kept, the first-order corrected deltas at the
  /// state's biases).
  NavState predict(const NavState& state_i) const;

  /// The state at the end of one more interval (arguments as integrate()) from the state at i:
  /// what integrate() then predict() would give, bit for bit, without adding the interval —
  /// this pre-integration is neither changed nor copied. It reads out a propagation between
  /// two readings, as many times as needed, while the integration itself only ever advances
  /// along whole readings (ImuPropagator). With the covariance on, the interval would move the
  /// bias Jacobians too: that case integrates a copy (exact, not cheap).
  NavState predictThrough(const NavState& state_i, double dt, const Eigen::Vector3d& gyro0,
                          const Eigen::Vector3d& accel0, const Eigen::Vector3d& gyro1,
                          const Eigen::Vector3d& accel1) const;

  /// The service's record of these deltas.
  PreintegratedDelta toDelta(Timestamp t0, Timestamp t1) const;

 private:
  struct Interval {
    double dt;
    Eigen::Vector3d gyro0, accel0, gyro1, accel1;
  };
  // The mid-point step of the deltas over one interval from the current ΔR: propagate() and
  // predictThrough() take the same numbers from here.
  struct Step {
    Eigen::Vector3d theta;  // ω̄ Δt
    Eigen::Quaterniond dq_step, dq_next;
    Eigen::Matrix3d R_k, R_k1;
    Eigen::Vector3d a0, a1, a_mid;
    double half_dt2;
  };
  Step step(const Interval& interval) const;
  // predict() from given deltas over `sum_dt` (the bias correction with this one's Jacobian).
  NavState predictFrom(const NavState& state_i, double sum_dt, const Eigen::Quaterniond& dq,
                       const Eigen::Vector3d& dv, const Eigen::Vector3d& dp) const;
  void reset();
  void propagate(const Interval& interval);

  ImuNoise noise_;
  bool with_covariance_ = true;
  Eigen::Vector3d bias_accel_;
  Eigen::Vector3d bias_gyro_;
  double sum_dt_ = 0.0;
  Eigen::Quaterniond dq_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d dv_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d dp_ = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 15, 15> jacobian_ = Eigen::Matrix<double, 15, 15>::Identity();
  Eigen::Matrix<double, 15, 15> covariance_ = Eigen::Matrix<double, 15, 15>::Zero();
  std::vector<Interval> intervals_;
};

}  // namespace vilog::imu
