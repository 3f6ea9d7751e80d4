#include "zero_velocity_factor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "vilog/state_names.h"

namespace vilog::imu {

ZeroVelocityFactor::ZeroVelocityFactor(KeyframeId k, double sigma_mps)
    : Factor(modality::kImu, k, 3, {state_names::navSpeedBias(k)}), sigma_(sigma_mps) {
  if (!(sigma_mps > 0.0) || !std::isfinite(sigma_mps)) {
    throw std::invalid_argument("ZeroVelocityFactor: sigma must be a positive number");
  }
}

bool ZeroVelocityFactor::evaluate(const double* const* parameters, double* residuals,
                                  double** jacobians) const {
  const double* v_w = parameters[0];
  for (int i = 0; i < 3; ++i) residuals[i] = v_w[i] / sigma_;
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    double* J = jacobians[0];  // 3 x 9, row-major
    std::fill(J, J + 27, 0.0);
    for (int i = 0; i < 3; ++i) J[i * 9 + i] = 1.0 / sigma_;
  }
  return true;
}

}  // namespace vilog::imu
