#pragma once
// Small fakes of what the kernel lends a sensor plugin: a graph that makes keyframes on request
// from a known trajectory, the batches, and a logger that keeps what it was told.
#include <Eigen/Geometry>
#include <algorithm>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "state/state_registry.h"
#include "vilog/graph_access.h"
#include "vilog/logger.h"
#include "vilog/pose.h"
#include "vilog/sensor_plugin.h"
#include "vilog/state_names.h"

namespace vilog::gnss::testing {

/// Keeps every message with its level.
class CapturingLogger final : public Logger {
 public:
  void log(LogLevel level, const std::string& message) const override {
    messages.push_back({level, message});
  }
  /// Warnings that contain `text`.
  int warningsWith(const std::string& text) const {
    return static_cast<int>(std::count_if(messages.begin(), messages.end(), [&](const auto& m) {
      return m.first == LogLevel::kWarn && m.second.find(text) != std::string::npos;
    }));
  }
  int warnings() const { return warningsWith(""); }
  mutable std::vector<std::pair<LogLevel, std::string>> messages;
};

/// A graph whose keyframes' poses come from `pose_at(t)` (the estimator's frame), created on
/// request when `initialized` and t <= `imu_until`.
class FakeGraph final : public GraphAccess {
 public:
  explicit FakeGraph(kernel::StateRegistryImpl& registry) : registry_(registry) {}

  KeyframeId requestNavState(Timestamp t, Timestamp tolerance) override {
    requests.push_back({t, tolerance});
    if (!initialized || t > imu_until) return kNoKeyframe;
    if (!keyframes_.empty() && t < keyframes_.front().stamp) return kNoKeyframe;
    for (const KeyframeInfo& kf : keyframes_) {
      if (std::llabs(kf.stamp - t) <= tolerance) return kf.id;
    }
    return addKeyframe(t);
  }

  /// Creates a keyframe at t (kept in time order) with its pose block.
  KeyframeId addKeyframe(Timestamp t) {
    const KeyframeId id = next_id_++;
    double x[7];
    pose_at(t).toArray(x);
    registry_.create(state_names::navPose(id), ManifoldKind::kPose, 0, x, "kernel", id);
    keyframes_.push_back({id, t});
    std::sort(keyframes_.begin(), keyframes_.end(),
              [](const KeyframeInfo& a, const KeyframeInfo& b) { return a.stamp < b.stamp; });
    return id;
  }

  std::vector<KeyframeInfo> keyframes() const override { return keyframes_; }
  std::optional<KeyframeInfo> keyframe(KeyframeId id) const override {
    for (const KeyframeInfo& kf : keyframes_) {
      if (kf.id == id) return kf;
    }
    return std::nullopt;
  }
  bool isActive(FactorId) const override { return true; }

  bool isDegraded(const std::string&, KeyframeId) const override { return false; }
  WorldFrame worldFrame() const override { return world; }
  bool declareWorldEnu(const GeodeticPoint& origin) override {
    if (world.enu) return false;
    world = WorldFrame{true, origin};
    return true;
  }
  bool transformWorld(const Pose& T_new_old, const GeodeticPoint& origin) override {
    transforms.push_back(T_new_old);
    if (world.enu) return false;
    const Eigen::Vector3d z = T_new_old.q * Eigen::Vector3d::UnitZ();
    if ((z - Eigen::Vector3d::UnitZ()).norm() > 1e-9 || refuse_transform) return false;
    for (const KeyframeInfo& kf : keyframes_) {
      double* x = registry_.find(state_names::navPose(kf.id));
      (T_new_old * Pose::fromArray(x)).toArray(x);
    }
    const std::function<Pose(Timestamp)> old = pose_at;
    pose_at = [old, T_new_old](Timestamp t) { return T_new_old * old(t); };
    world = WorldFrame{true, origin};
    // As the kernel: every sensor is told, the world frame already the new one.
    for (SensorPlugin* sensor : sensors) sensor->onWorldTransform(T_new_old);
    return true;
  }

  /// The oldest keyframe leaves: the sensor is told, then its block is removed.
  void marginalizeOldest(SensorPlugin& sensor);

  std::function<Pose(Timestamp)> pose_at = [](Timestamp) { return Pose(); };
  WorldFrame world;
  bool initialized = true;
  Timestamp imu_until = INT64_MAX;
  bool refuse_transform = false;
  std::vector<std::pair<Timestamp, Timestamp>> requests;
  std::vector<Pose> transforms;  // every call, accepted or refused
  std::vector<SensorPlugin*> sensors;  // told of an accepted transform (onWorldTransform)

 private:
  kernel::StateRegistryImpl& registry_;
  std::vector<KeyframeInfo> keyframes_;
  KeyframeId next_id_ = 0;
};

/// Keeps what a sensor emits.
class FakeBatch final : public WindowBatch {
 public:
  FactorId add(std::shared_ptr<const Factor> factor) override {
    factors.push_back(std::move(factor));
    return next_id_++;
  }
  void retire(FactorId id) override { retired.push_back(id); }
  std::vector<std::shared_ptr<const Factor>> factors;
  std::vector<FactorId> retired;

 private:
  FactorId next_id_ = 0;
};

class FakeMarginalizationBatch final : public MarginalizationBatch {
 public:
  explicit FakeMarginalizationBatch(KeyframeId leaving) : leaving_(leaving) {}
  KeyframeId leaving() const override { return leaving_; }
  void marginalize(const std::string& block) override { marginalized.push_back(block); }
  void reanchor(const std::string& block, KeyframeId) override { reanchored.push_back(block); }
  WindowBatch& changes() override { return changes_; }
  std::vector<std::string> marginalized, reanchored;

 private:
  KeyframeId leaving_;
  FakeBatch changes_;
};

inline void FakeGraph::marginalizeOldest(SensorPlugin& sensor) {
  const KeyframeInfo oldest = keyframes_.front();
  FakeMarginalizationBatch batch(oldest.id);
  sensor.onMarginalize(batch);
  keyframes_.erase(keyframes_.begin());
  registry_.remove(state_names::navPose(oldest.id));
}

}  // namespace vilog::gnss::testing
