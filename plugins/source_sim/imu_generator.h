#pragma once
#include <cstdint>

#include "random_stream.h"
#include "sensor_setup.h"
#include "stream_generator.h"
#include "trajectory.h"

namespace vilog::sim {

/// IMU readings from the exact trajectory derivatives: ω_b, and f_b = R_w_bᵀ (a_w + [0, 0,
/// kGravity]), plus (when noise is on) turn-on bias, bias random walk and white noise, each
/// sample k at k / rate on the IMU clock (the reference clock: t_true = t_stamp). Samples in a
/// loss interval are dropped, the random draws still made, so a loss changes no other sample.
class ImuGenerator : public StreamGenerator {
 public:
  ImuGenerator(const ImuSetup& setup, const Trajectory& trajectory, double duration_s,
               Timestamp start_ns, std::uint64_t seed);

  bool next(MeasurementData& out) override;

  /// The true biases at the last sample made (gyro, accel).
  const Eigen::Vector3d& gyroBias() const { return bg_; }
  const Eigen::Vector3d& accelBias() const { return ba_; }

 private:
  ImuSetup setup_;
  const Trajectory& trajectory_;
  double duration_s_;
  Timestamp start_ns_;
  RandomStream rng_;
  long long k_ = 0;
  Eigen::Vector3d bg_ = Eigen::Vector3d::Zero(), ba_ = Eigen::Vector3d::Zero();
};

}  // namespace vilog::sim
