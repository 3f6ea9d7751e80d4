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

ImuPropagator::PropagationCache* ImuPropagator::integrationFrom(
    Timestamp t0, const NavState& s0, Timestamp t, std::optional<PropagationCache>& local) const {
  bool reusable = cache_ && cache_->t0 == t0 && cache_->bias_accel == s0.bias_accel &&
                  cache_->bias_gyro == s0.bias_gyro;
  if (reusable) {
    // The buffer still holds the reading the integration stopped at (not replaced under it).
    const auto held = buffer_.at(cache_->last.stamp);
    reusable = held && held->gyro_b == cache_->last.gyro_b && held->accel_b == cache_->last.accel_b;
  }
  if (reusable && t >= cache_->last.stamp) return &*cache_;
  const auto first = buffer_.at(t0);
  if (!first) return nullptr;
  // Deltas only: propagation needs no covariance (the kernel may ask at every reading).
  PropagationCache fresh{t0, s0.bias_accel, s0.bias_gyro, *first,
                         Preintegration(noise_, s0.bias_accel, s0.bias_gyro, false)};
  if (reusable) {
    // Earlier than the integration kept (a late measurement): integrate afresh, keep the cache.
    local = std::move(fresh);
    return &*local;
  }
  cache_ = std::move(fresh);
  return &*cache_;
}

NavSample ImuPropagator::readOut(const PropagationCache& run, const NavState& s0, Timestamp t,
                                 const ImuSample& reading) const {
  // The last interval, up to the reading at t, is not added: the next time may go further.
  const NavState s = t > run.last.stamp
                         ? run.pre.predictThrough(s0, toSeconds(t - run.last.stamp),
                                                  run.last.gyro_b, run.last.accel_b,
                                                  reading.gyro_b, reading.accel_b)
                         : run.pre.predict(s0);
  NavSample out;
  out.stamp = t;
  out.T_w_b = Pose(s.p_w_b, s.q_w_b);
  out.v_w = s.v_w;
  out.omega_b = reading.gyro_b - s.bias_gyro;
  out.acc_w = s.q_w_b * (reading.accel_b - s.bias_accel) - Eigen::Vector3d(0, 0, kGravity);
  out.bias_accel = s.bias_accel;
  out.bias_gyro = s.bias_gyro;
  return out;
}

bool ImuPropagator::navStateAt(Timestamp t, NavSample& out) const {
  Timestamp t0 = 0;
  NavState s0;
  if (!initial_ || !anchorFor(t, t0, s0)) return false;
  const auto reading = buffer_.at(t);
  if (!reading || !buffer_.covers(t0, t)) return false;
  std::optional<PropagationCache> local;
  PropagationCache* run = integrationFrom(t0, s0, t, local);
  if (run == nullptr) return false;
  buffer_.integrateBefore(t, run->pre, run->last);
  out = readOut(*run, s0, t, *reading);
  return true;
}

std::size_t ImuPropagator::navStatesAt(const Timestamp* stamps, std::size_t count,
                                       NavSample* out) const {
  if (!initial_) return 0;
  // The anchor of the current run of stamps, and the first keyframe stamp after the time it
  // was looked up at: only from there can a later stamp have another anchor.
  Timestamp t0 = 0;
  NavState s0;
  Timestamp next_keyframe = kTimestampMin;
  std::optional<PropagationCache> local;
  PropagationCache* run = nullptr;      // the integration from the anchor ...
  std::optional<ImuBuffer::Walk> walk;  // ... and the walk along the readings that extends it
  for (std::size_t i = 0; i < count; ++i) {
    const Timestamp t = stamps[i];
    if (i > 0 && t < stamps[i - 1]) return i;
    if (i == 0 || t >= next_keyframe) {
      Timestamp anchor = 0;
      NavState s;
      if (!anchorFor(t, anchor, s)) return i;
      // A keyframe without blocks yet leaves the anchor as it was: the integration goes on.
      if (!walk || anchor != t0 || s.bias_accel != s0.bias_accel ||
          s.bias_gyro != s0.bias_gyro) {
        walk.reset();
        run = nullptr;
      }
      t0 = anchor;
      s0 = s;
      const auto next = std::upper_bound(
          keyframes_.begin(), keyframes_.end(), t,
          [](Timestamp a, const KeyframeInfo& k) { return a < k.stamp; });
      next_keyframe = next == keyframes_.end() ? kTimestampMax : next->stamp;
    }
    if (!walk) {
      if (!buffer_.covers(t0, t)) return i;
      run = integrationFrom(t0, s0, t, local);
      if (run == nullptr) return i;
      walk.emplace(buffer_, run->pre, run->last);
    }
    const auto reading = walk->advanceTo(t);  // beyond the newest reading: nothing
    if (!reading) return i;
    out[i] = readOut(*run, s0, t, *reading);
  }
  return count;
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
