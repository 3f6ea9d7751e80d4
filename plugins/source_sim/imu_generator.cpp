#include "imu_generator.h"

#include <cmath>

#include "vilog/constants.h"

namespace vilog::sim {

ImuGenerator::ImuGenerator(const ImuSetup& setup, const Trajectory& trajectory, double duration_s,
                           Timestamp start_ns, std::uint64_t seed)
    : setup_(setup), trajectory_(trajectory), duration_s_(duration_s), start_ns_(start_ns), rng_(seed, setup.name) {
  const Eigen::Vector3d g0 = rng_.normal3(), a0 = rng_.normal3();
  if (setup_.noise) {
    bg_ = setup_.gyro_bias_sigma * g0;
    ba_ = setup_.accel_bias_sigma * a0;
  }
}

bool ImuGenerator::next(MeasurementData& out) {
  const double dt = 1.0 / setup_.rate_hz;
  while (true) {
    const Timestamp stamp = tickStamp(start_ns_, k_, setup_.rate_hz);
    const double t = static_cast<double>(stamp - start_ns_) * 1e-9;
    if (t > duration_s_ + 1e-9) return false;
    ++k_;
    const KinematicState x = trajectory_.at(t);
    ImuSample s;
    s.stamp = stamp;
    s.gyro_b = x.omega_b;
    s.accel_b = x.R_w_b.transpose() * (x.a_w_b + Eigen::Vector3d(0, 0, kGravity));
    // Always draw, so the stream's numbers do not depend on the loss intervals.
    const Eigen::Vector3d ng = rng_.normal3(), na = rng_.normal3();
    const Eigen::Vector3d wg = rng_.normal3(), wa = rng_.normal3();
    if (setup_.noise) {
      s.gyro_b += bg_ + setup_.gyro_noise_density / std::sqrt(dt) * ng;
      s.accel_b += ba_ + setup_.accel_noise_density / std::sqrt(dt) * na;
      bg_ += setup_.gyro_bias_rw * std::sqrt(dt) * wg;
      ba_ += setup_.accel_bias_rw * std::sqrt(dt) * wa;
    }
    if (setup_.loss.contains(t)) {
      faults_.add(stamp, "loss");
      continue;
    }
    out = s;
    return true;
  }
}

}  // namespace vilog::sim
