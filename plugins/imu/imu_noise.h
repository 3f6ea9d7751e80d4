#pragma once

namespace vilog::imu {

/// The IMU noise model in the units of Kalibr's imu.yaml: continuous-time white-noise densities
/// and bias random walks. A sample of a white noise of density σ has standard deviation σ/√Δt;
/// a bias random walk grows by σ_rw·√Δt over Δt. Defaults: the ADIS16465 of the i2Nav-Robot
/// platform (the simulator's defaults).
struct ImuNoise {
  /// Gyroscope white noise, rad/s/√Hz.
  double gyroscope_noise_density = 4.36e-5;
  /// Accelerometer white noise, m/s²/√Hz.
  double accelerometer_noise_density = 6.2e-4;
  /// Gyroscope bias random walk, rad/s²/√Hz.
  double gyroscope_random_walk = 3.1e-7;
  /// Accelerometer bias random walk, m/s³/√Hz.
  double accelerometer_random_walk = 1.1e-6;
};

}  // namespace vilog::imu
