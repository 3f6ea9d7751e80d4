#pragma once

namespace vilog {

/// Standard gravity in m/s². The one gravity constant of vilog: the simulator and the estimator
/// both use it, with g^w = [0, 0, kGravity] in the ENU world frame, so that the accelerometer's
/// specific force is f_b = R_w_bᵀ (a_w + g^w) (+kGravity on the body's up axis at rest, level).
inline constexpr double kGravity = 9.80665;

}  // namespace vilog
