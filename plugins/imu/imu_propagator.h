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
  bool preintegrate(Timestamp t0, Timestamp t1, PreintegratedDelta& out) const override;

 private:
  ImuNoise noise_;
  const StateRegistry* states_ = nullptr;
  std::optional<NavState> initial_;
  Timestamp initial_stamp_ = 0;
  ImuBuffer buffer_;
  std::vector<KeyframeInfo> keyframes_;
};

}  // namespace vilog::imu
