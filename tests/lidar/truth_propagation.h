#pragma once
// A propagation answering with the simulator's true motion, for the LiDAR tests that de-skew
// simulated sweeps (deskew_test, depth_provider_test).
#include "trajectory.h"
#include "vilog/services/imu_propagation.h"
#include "vilog/time.h"

namespace vilog::lidar::test {

// A propagation answering with the simulator's truth (ω_b of the trajectory, zero biases), with
// a settable coverage; counts the navStatesAt() calls.
class TruthPropagation final : public ImuPropagation {
 public:
  TruthPropagation(const sim::Trajectory& trajectory, Timestamp start_ns)
      : trajectory_(trajectory), start_ns_(start_ns) {}

  bool navStateAt(Timestamp t, NavSample& out) const override {
    if (t > covered_ || t < refuse_before_) return false;
    const sim::KinematicState x = trajectory_.at(toSeconds(t - start_ns_));
    out.stamp = t;
    out.T_w_b = x.pose();
    out.v_w = x.v_w_b;
    out.omega_b = x.omega_b;
    out.acc_w = x.a_w_b;
    return true;
  }
  std::size_t navStatesAt(const Timestamp* stamps, std::size_t count, NavSample* out) const override {
    ++calls_;
    return ImuPropagation::navStatesAt(stamps, count, out);
  }
  Timestamp coveredUntil() const override { return covered_; }
  bool preintegrate(Timestamp, Timestamp, PreintegratedDelta&) const override { return false; }

  Timestamp covered_ = kTimestampMax;
  Timestamp refuse_before_ = kTimestampMin;
  mutable int calls_ = 0;

 private:
  const sim::Trajectory& trajectory_;
  Timestamp start_ns_;
};

}  // namespace vilog::lidar::test
