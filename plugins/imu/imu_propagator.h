#pragma once
#include <optional>
#include <vector>

#include "imu_buffer.h"
#include "imu_noise.h"
#include "preintegration.h"
#include "vilog/graph_access.h"
#include "vilog/services/imu_propagation.h"
#include "vilog/state_registry.h"

namespace vilog::imu {

/// The ImuPropagation service of the IMU plugin. It owns the IMU readings and knows the
/// window's keyframes (told by the plugin), and propagates from the nearest keyframe at or
/// before the requested time at that keyframe's CURRENT estimate in the state registry
/// (pose, velocity, biases); before any keyframe, from the initial state. Shared between the
/// plugin and the service registry, so it stays valid as long as either holds it.
///
/// navStateAt() is asked often (the kernel's keyframe schedule every few IMU readings, the GNSS
/// plugin at every fix, the outputs), mostly at increasing times from the same anchor: the
/// pre-integration from the anchor is kept and extended along the readings instead of being
/// redone from the anchor at every call (ImuBuffer::integrateBefore: the same numbers as a
/// fresh integration, bit for bit). It is reused while the anchor's stamp and biases are
/// unchanged (the deltas depend on nothing else; the anchor's pose and velocity are applied
/// afresh at every call), and rebuilt otherwise. The buffer's readings are only appended or
/// dropped from the front, so what was integrated stays valid (a buffer whose readings were
/// replaced is noticed: the reading the integration stopped at must still be there, unchanged).
/// navStatesAt() (a sweep's column times) goes through the same cache in one pass.
///
/// Thread safety: none, as ImuPropagation says. The cache makes the const calls navStateAt()
/// and navStatesAt() mutating ones, so even two const calls at once race; the plugin's own
/// calls (consume, emit) change the buffer and the keyframes. Everything runs on the kernel's
/// run-loop thread; a consumer with a thread of its own serialises its calls with it.
class ImuPropagator final : public ImuPropagation {
 public:
  ImuPropagator() = default;

  void setNoise(const ImuNoise& noise) { noise_ = noise; }
  const ImuNoise& noise() const { return noise_; }
  /// The registry to read keyframe estimates from (null: only the initial state is used).
  void setStates(const StateRegistry* states) { states_ = states; }
  /// The initial state at `stamp` (the end of the static period, or the given initial state).
  void setInitialState(Timestamp stamp, const NavState& state);
  bool initialized() const { return initial_.has_value(); }
  Timestamp initialStamp() const { return initial_stamp_; }
  const NavState& initialState() const { return *initial_; }

  /// The readings (the plugin appends validated ones and prunes old ones).
  ImuBuffer& buffer() { return buffer_; }
  const ImuBuffer& buffer() const { return buffer_; }

  /// The window's keyframes as the plugin knows them, sorted by stamp.
  void addKeyframe(const KeyframeInfo& keyframe);
  void removeKeyframe(KeyframeId id);
  const std::vector<KeyframeInfo>& keyframes() const { return keyframes_; }

  /// The current estimate of a keyframe's navigation blocks, or nothing when they are missing.
  std::optional<NavState> keyframeState(KeyframeId id) const;

  /// The state propagation starts from for time t: the newest keyframe at or before t whose
  /// blocks exist, else the initial state (when t >= its stamp). Nothing otherwise.
  bool anchorFor(Timestamp t, Timestamp& stamp, NavState& state) const;

  // --- ImuPropagation ---
  bool navStateAt(Timestamp t, NavSample& out) const override;
  /// One pass: the anchor is looked up again only when a stamp reaches the next keyframe, the
  /// integration from it advances once along the readings (the cache's, as navStateAt() uses
  /// it), and each stamp is read out through its last, partial interval without adding it
  /// (Preintegration::predictThrough: no copy per stamp). Each answer is navStateAt()'s, bit
  /// for bit. The cache is used and left as navStateAt() uses it (extended, or rebuilt for a
  /// new anchor; a run of stamps before what it holds is integrated apart, once).
  std::size_t navStatesAt(const Timestamp* stamps, std::size_t count,
                          NavSample* out) const override;
  /// The newest buffered reading once the initial state exists; kTimestampMin before (and
  /// with no readings). An upper end only: the plugin drops readings before its oldest
  /// keyframe, which anchors everything after it.
  Timestamp coveredUntil() const override;
  bool preintegrate(Timestamp t0, Timestamp t1, PreintegratedDelta& out) const override;

 private:
  ImuNoise noise_;
  const StateRegistry* states_ = nullptr;
  std::optional<NavState> initial_;
  Timestamp initial_stamp_ = 0;
  ImuBuffer buffer_;
  std::vector<KeyframeInfo> keyframes_;

  // The deltas-only pre-integration of navStateAt() from an anchor, up to the newest reading
  // strictly before the last time asked (see the class comment).
  struct PropagationCache {
    Timestamp t0 = 0;
    Eigen::Vector3d bias_accel = Eigen::Vector3d::Zero();
    Eigen::Vector3d bias_gyro = Eigen::Vector3d::Zero();
    ImuSample last;  // the newest reading integrated (at t0 when none yet)
    Preintegration pre;
  };
  mutable std::optional<PropagationCache> cache_;

  // The integration to read time t out of, from the anchor (t0, s0): the cache when it holds
  // this anchor at these biases and has not passed t (rebuilt when it holds another), else,
  // when it has passed t, one started afresh in `local`. Null when the readings do not reach t0.
  PropagationCache* integrationFrom(Timestamp t0, const NavState& s0, Timestamp t,
                                    std::optional<PropagationCache>& local) const;
  // The state at t from `run` integrated up to the newest reading before t: the last
  // interval, up to `reading` = the reading at t, is read through, not added.
  NavSample readOut(const PropagationCache& run, const NavState& s0, Timestamp t,
                    const ImuSample& reading) const;
};

}  // namespace vilog::imu
