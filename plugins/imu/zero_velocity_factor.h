#pragma once
#include "vilog/factor.h"
#include "vilog/ids.h"

namespace vilog::imu {

/// Zero-velocity update (ZUPT) on a keyframe known to be at rest (modality 'I', 3-dim):
///   e = v_w / σ
/// on the keyframe's nav/k/speed_bias block (its first three entries are v_w). At rest the
/// IMU factors alone let the velocity, and with it the position, drift by the unobserved
/// accelerometer bias and tilt; this factor holds them, and makes the vertical accelerometer
/// bias observable during the static start.
class ZeroVelocityFactor final : public Factor {
 public:
  /// σ > 0 in m/s (std::invalid_argument otherwise).
  ZeroVelocityFactor(KeyframeId k, double sigma_mps);

  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override;

  double sigma() const { return sigma_; }

 private:
  double sigma_;
};

}  // namespace vilog::imu
