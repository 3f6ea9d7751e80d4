#include "imu_propagator.h"

#include <algorithm>

#include "vilog/constants.h"
#include "vilog/state_names.h"

namespace vilog::imu {

void ImuPropagator::setInitialState(Timestamp stamp, const NavState& state) {
  initial_ = state;
  initial_stamp_ = stamp;
}

void ImuPropagator::addKeyframe(const KeyframeInfo& keyframe) {
  removeKeyframe(keyframe.id);
  auto it = std::upper_bound(
      keyframes_.begin(), keyframes_.end(), keyframe.stamp,
      [](Timestamp t, const KeyframeInfo& k) { return t < k.stamp; });
  keyframes_.insert(it, keyframe);
}

void ImuPropagator::removeKeyframe(KeyframeId id) {
  keyframes_.erase(std::remove_if(keyframes_.begin(), keyframes_.end(),
                                  [id](const KeyframeInfo& k) { return k.id == id; }),
                   keyframes_.end());
}

std::optional<NavState> ImuPropagator::keyframeState(KeyframeId id) const {
  if (states_ == nullptr) return std::nullopt;
  const double* pose = states_->find(state_names::navPose(id));
  const double* sb = states_->find(state_names::navSpeedBias(id));
  if (pose == nullptr || sb == nullptr) return std::nullopt;
  const BlockInfo* info = states_->info(state_names::navPose(id));
  if (info != nullptr && info->status == BlockStatus::kMarginalized) return std::nullopt;
  NavState s;
  s.p_w_b = Eigen::Vector3d(pose);
  s.q_w_b = Eigen::Quaterniond(pose[6], pose[3], pose[4], pose[5]).normalized();
  s.v_w = Eigen::Vector3d(sb);
  s.bias_accel = Eigen::Vector3d(sb + 3);
  s.bias_gyro = Eigen::Vector3d(sb + 6);
  return s;
}

bool ImuPropagator::anchorFor(Timestamp t, Timestamp& stamp, NavState& state) const {
  for (auto it = keyframes_.rbegin(); it != keyframes_.rend(); ++it) {
    if (it->stamp > t) continue;
    if (const auto s = keyframeState(it->id)) {
      stamp = it->stamp;
      state = *s;
      return true;
    }
  }
  if (initial_ && t >= initial_stamp_) {
    stamp = initial_stamp_;
    state = *initial_;
    return true;
  }
  return false;
}

Timestamp ImuPropagator::coveredUntil() const {
  if (!initialized() || buffer_.empty()) return kTimestampMin;
  return buffer_.newest();
}

bool ImuPropagator::navStateAt(Timestamp t, NavSample& out) const {
  Timestamp t0 = 0;
  NavState s0;
  if (!initial_ || !anchorFor(t, t0, s0)) return false;
  const auto reading = buffer_.at(t);
  if (!reading || !buffer_.covers(t0, t)) return false;
  // Deltas only: propagation needs no covariance (the kernel may ask at every reading).
  bool reusable = cache_ && cache_->t0 == t0 && cache_->bias_accel == s0.bias_accel &&
                  cache_->bias_gyro == s0.bias_gyro;
  if (reusable) {
    // The buffer still holds the reading the integration stopped at (not replaced under it).
    const auto held = buffer_.at(cache_->last.stamp);
    reusable = held && held->gyro_b == cache_->last.gyro_b && held->accel_b == cache_->last.accel_b;
  }
  std::optional<Preintegration> fresh;
  const Preintegration* pre = nullptr;
  if (reusable && t < cache_->last.stamp) {
    // Earlier than the integration kept (a late measurement): integrate afresh, keep the cache.
    fresh = buffer_.preintegrate(t0, t, noise_, s0.bias_accel, s0.bias_gyro, false);
    if (!fresh) return false;
    pre = &*fresh;
  } else {
    if (!reusable) {
      const auto first = buffer_.at(t0);
      if (!first) return false;
      cache_ = PropagationCache{t0, s0.bias_accel, s0.bias_gyro, *first,
                                Preintegration(noise_, s0.bias_accel, s0.bias_gyro, false)};
    }
    buffer_.integrateBefore(t, cache_->pre, cache_->last);
    pre = &cache_->pre;
    if (t > cache_->last.stamp) {
      // The last interval, up to the reading at t, on a copy: the next call may go further.
      fresh = cache_->pre;
      fresh->integrate(toSeconds(t - cache_->last.stamp), cache_->last.gyro_b,
                       cache_->last.accel_b, reading->gyro_b, reading->accel_b);
      pre = &*fresh;
    }
  }
  const NavState s = pre->predict(s0);
  out.stamp = t;
  out.T_w_b = Pose(s.p_w_b, s.q_w_b);
  out.v_w = s.v_w;
  out.omega_b = reading->gyro_b - s.bias_gyro;
  out.acc_w = s.q_w_b * (reading->accel_b - s.bias_accel) - Eigen::Vector3d(0, 0, kGravity);
  out.bias_accel = s.bias_accel;
  out.bias_gyro = s.bias_gyro;
  return true;
}

bool ImuPropagator::preintegrate(Timestamp t0, Timestamp t1, PreintegratedDelta& out) const {
  if (t1 <= t0) return false;
  Timestamp ta = 0;
  NavState s;
  Eigen::Vector3d ba = Eigen::Vector3d::Zero(), bg = Eigen::Vector3d::Zero();
  if (anchorFor(t0, ta, s)) {
    ba = s.bias_accel;
    bg = s.bias_gyro;
  } else if (initial_) {
    ba = initial_->bias_accel;
    bg = initial_->bias_gyro;
  }
  const auto pre = buffer_.preintegrate(t0, t1, noise_, ba, bg);
  if (!pre) return false;
  out = pre->toDelta(t0, t1);
  return true;
}

}  // namespace vilog::imu
