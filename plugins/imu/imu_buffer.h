#pragma once
#include <deque>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "imu_noise.h"
#include "preintegration.h"
#include "vilog/measurements/imu_sample.h"
#include "vilog/time.h"

namespace vilog::imu {

/// The IMU readings kept for pre-integration and propagation, in strictly increasing stamp
/// order (the caller validates them). Readings between samples are linearly interpolated.
class ImuBuffer {
 public:
  /// Appends a reading whose stamp is after the newest one (the caller checks).
  void push(const ImuSample& sample) { samples_.push_back(sample); }
  bool empty() const { return samples_.empty(); }
  std::size_t size() const { return samples_.size(); }
  Timestamp oldest() const { return samples_.front().stamp; }
  Timestamp newest() const { return samples_.back().stamp; }
  const std::deque<ImuSample>& samples() const { return samples_; }

  /// Whether [t0, t1] lies inside the readings.
  bool covers(Timestamp t0, Timestamp t1) const;

  /// The reading at t (linear interpolation between the readings around it), or nothing when t
  /// is outside the buffer.
  std::optional<ImuSample> at(Timestamp t) const;

  /// The readings of [t0, t1] (t0 <= t1): an interpolated reading at t0, every reading strictly
  /// inside, an interpolated one at t1. Empty when the buffer does not cover the interval.
  std::vector<ImuSample> between(Timestamp t0, Timestamp t1) const;

  /// Pre-integrates [t0, t1] at the given biases (mid-point between consecutive readings of
  /// between()), or nothing when the buffer does not cover it. `with_covariance` false: the
  /// deltas only (see Preintegration).
  std::optional<Preintegration> preintegrate(Timestamp t0, Timestamp t1, const ImuNoise& noise,
                                             const Eigen::Vector3d& bias_accel,
                                             const Eigen::Vector3d& bias_gyro,
                                             bool with_covariance = true) const;

  /// Continues a pre-integration along the readings: integrates, into `pre`, the interval from
  /// `last` to each reading strictly after last.stamp and strictly before `t`, and leaves
  /// `last` at the newest reading integrated. Starting from an empty `pre` and last = at(t0),
  /// then adding the interval from `last` to at(t1), integrates exactly the intervals
  /// preintegrate(t0, t1) integrates, in the same order (the same numbers, bit for bit): an
  /// integration can so be extended as readings arrive instead of being redone from t0.
  void integrateBefore(Timestamp t, Preintegration& pre, ImuSample& last) const;

  /// integrateBefore() and at() along non-decreasing times without a search per time (the
  /// column times of a sweep: ImuPropagator::navStatesAt). Holds `pre` and `last` as
  /// integrateBefore() takes them (last.stamp at or after the oldest reading) and a position
  /// in the readings: valid while the buffer and those two are not changed otherwise.
  class Walk {
   public:
    Walk(const ImuBuffer& buffer, Preintegration& pre, ImuSample& last);
    /// For t at or after last.stamp and after the previous t: nothing when t is beyond the
    /// newest reading (then nothing is integrated); else integrateBefore(t, pre, last), and
    /// the reading at t, as at(t) gives it.
    std::optional<ImuSample> advanceTo(Timestamp t);

   private:
    const std::deque<ImuSample>& samples_;
    Preintegration& pre_;
    ImuSample& last_;
    std::size_t next_;  // the first reading after last_.stamp
  };

  /// Drops the readings no longer needed for times at or after t (keeps the last one at or
  /// before t).
  void dropBefore(Timestamp t);

 private:
  std::deque<ImuSample> samples_;
};

}  // namespace vilog::imu
