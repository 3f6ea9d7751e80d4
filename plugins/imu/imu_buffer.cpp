#include "imu_buffer.h"

#include <algorithm>

namespace vilog::imu {
namespace {

ImuSample lerp(const ImuSample& a, const ImuSample& b, Timestamp t) {
  if (t == a.stamp) return a;
  if (t == b.stamp) return b;
  const double s = static_cast<double>(t - a.stamp) / static_cast<double>(b.stamp - a.stamp);
  ImuSample out;
  out.stamp = t;
  out.gyro_b = (1.0 - s) * a.gyro_b + s * b.gyro_b;
  out.accel_b = (1.0 - s) * a.accel_b + s * b.accel_b;
  return out;
}

bool stampLess(const ImuSample& s, Timestamp t) { return s.stamp < t; }

}  // namespace

bool ImuBuffer::covers(Timestamp t0, Timestamp t1) const {
  return !samples_.empty() && t0 <= t1 && t0 >= samples_.front().stamp &&
         t1 <= samples_.back().stamp;
}

std::optional<ImuSample> ImuBuffer::at(Timestamp t) const {
  if (!covers(t, t)) return std::nullopt;
  auto it = std::lower_bound(samples_.begin(), samples_.end(), t, stampLess);
  if (it->stamp == t) return *it;
  return lerp(*(it - 1), *it, t);
}

std::vector<ImuSample> ImuBuffer::between(Timestamp t0, Timestamp t1) const {
  std::vector<ImuSample> out;
  if (!covers(t0, t1)) return out;
  auto it = std::lower_bound(samples_.begin(), samples_.end(), t0, stampLess);
  out.push_back(it->stamp == t0 ? *it : lerp(*(it - 1), *it, t0));
  if (it->stamp == t0) ++it;
  for (; it != samples_.end() && it->stamp < t1; ++it) out.push_back(*it);
  if (t1 > t0) {
    // `it` is the first reading at or after t1 (it exists: t1 <= newest).
    out.push_back(it->stamp == t1 ? *it : lerp(*(it - 1), *it, t1));
  }
  return out;
}

std::optional<Preintegration> ImuBuffer::preintegrate(Timestamp t0, Timestamp t1,
                                                      const ImuNoise& noise,
                                                      const Eigen::Vector3d& bias_accel,
                                                      const Eigen::Vector3d& bias_gyro,
                                                      bool with_covariance) const {
  const std::vector<ImuSample> readings = between(t0, t1);
  if (readings.empty()) return std::nullopt;
  Preintegration pre(noise, bias_accel, bias_gyro, with_covariance);
  for (std::size_t k = 1; k < readings.size(); ++k) {
    const ImuSample& a = readings[k - 1];
    const ImuSample& b = readings[k];
    pre.integrate(toSeconds(b.stamp - a.stamp), a.gyro_b, a.accel_b, b.gyro_b, b.accel_b);
  }
  return pre;
}

void ImuBuffer::integrateBefore(Timestamp t, Preintegration& pre, ImuSample& last) const {
  auto it = std::upper_bound(samples_.begin(), samples_.end(), last.stamp,
                             [](Timestamp s, const ImuSample& r) { return s < r.stamp; });
  for (; it != samples_.end() && it->stamp < t; ++it) {
    pre.integrate(toSeconds(it->stamp - last.stamp), last.gyro_b, last.accel_b, it->gyro_b,
                  it->accel_b);
    last = *it;
  }
}

ImuBuffer::Walk::Walk(const ImuBuffer& buffer, Preintegration& pre, ImuSample& last)
    : samples_(buffer.samples_), pre_(pre), last_(last) {
  next_ = static_cast<std::size_t>(
      std::upper_bound(samples_.begin(), samples_.end(), last.stamp,
                       [](Timestamp s, const ImuSample& r) { return s < r.stamp; }) -
      samples_.begin());
}

std::optional<ImuSample> ImuBuffer::Walk::advanceTo(Timestamp t) {
  if (samples_.empty() || t < samples_.front().stamp || t > samples_.back().stamp) {
    return std::nullopt;
  }
  // integrateBefore(t, pre_, last_) from the position kept.
  for (; next_ < samples_.size() && samples_[next_].stamp < t; ++next_) {
    const ImuSample& r = samples_[next_];
    pre_.integrate(toSeconds(r.stamp - last_.stamp), last_.gyro_b, last_.accel_b, r.gyro_b,
                   r.accel_b);
    last_ = r;
  }
  // at(t): the readings before next_ are at or before last_.stamp <= t, so the first reading
  // at or after t is next_ - 1 (when exactly at t) or next_ (it exists: t <= newest).
  if (next_ > 0 && samples_[next_ - 1].stamp == t) return samples_[next_ - 1];
  if (samples_[next_].stamp == t) return samples_[next_];
  return lerp(samples_[next_ - 1], samples_[next_], t);
}

void ImuBuffer::dropBefore(Timestamp t) {
  while (samples_.size() >= 2 && samples_[1].stamp <= t) samples_.pop_front();
}

}  // namespace vilog::imu
