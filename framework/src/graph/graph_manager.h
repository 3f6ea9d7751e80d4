#pragma once
#include <memory>

#include <ceres/loss_function.h>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "graph/calibration_observability.h"
#include "graph/factor_set.h"
#include "graph/graph_options.h"
#include "graph/keyframe_set.h"
#include "graph/marginalization_prior.h"
#include "graph/measurement_period.h"
#include "output/window_record.h"
#include "vilog/elastic_policy.h"
#include "vilog/graph_access.h"
#include "vilog/logger.h"
#include "vilog/sensor_plugin.h"
#include "vilog/service.h"

namespace ceres {
class Manifold;
class Problem;
}  // namespace ceres

namespace vilog::kernel {

class StateRegistryImpl;

/// What one solved window gives: its record and the keyframes that left the window
/// (oldest first) with their smoothed pose at the moment they left.
struct WindowResult {
  WindowRecord record;
  std::vector<KeyframeEstimate> marginalized;
};

/// The graph manager (DESIGN.md, "Graph manager"; docs/estimator_protocol.md): owns the sliding
/// window of keyframes, the window's ceres::Problem (windowProblemOptions(): shared manifolds,
/// fast removal), the factors (FactorSet) and the marginalisation prior, and runs Algorithm 1.
///
/// Keyframes: made on schedule (scheduleKeyframe(), GraphOptions::keyframe, through the
/// ImuPropagation service found in the ServiceRegistry) or on request (requestNavState()); the
/// kernel creates `nav/<kf>/pose` and `nav/<kf>/speed_bias` (owner "kernel", anchored at kf)
/// from ImuPropagation::navStateAt and calls every sensor's onKeyframe(). Without the service,
/// no keyframe is made (kNoKeyframe).
///
/// solveWindow(): emit() of every sensor (one SensorWindowBatch each); N1 LM iterations; D of
/// every active factor to the policy; its removals applied (sticky; I and P refused and
/// logged) and its degraded pairs recorded; N2 iterations; then, while the window holds more
/// than GraphOptions::window keyframes, marginalisation of the oldest: onMarginalize() to every
/// sensor, then the Schur complement over every active factor touching the leaving blocks
/// (nav blocks of the keyframe + the blocks the sensors named + any other block still anchored
/// there) into a new MarginalizationPrior on the blocks they connect to, linearised once at the
/// current estimate (the previous prior joins when it touches the leaving blocks). While the
/// sensors' onMarginalize() runs, keyframes() still lists the leaving keyframe (first), so that
/// a sensor can pick the keyframe it re-anchors at (keyframes()[1]). A block named both for
/// marginalisation and re-anchoring is marginalised (the re-anchoring is refused, logged).
///
/// Per window (WindowRecord): the active topology (the modality letters of the sensors that are
/// active: a sensor is active while it has a surviving factor on a keyframe no older than its
/// expectedGap() before the newest keyframe — a factor on no keyframe counts at the newest
/// keyframe whose nav blocks it touches; failed sensors and the prior excluded), factors per modality before/after culling (every active factor
/// of the window), the frames the policy declared degraded in this window (sticky: that sensor's later factors on
/// that keyframe are refused, isDegraded()), the failed modalities, the wall time of the
/// whole of solveWindow(), the newest keyframe's pose, the sensors' report(), and the rank and
/// smallest eigenvalue of Λ_θ (eq. 18: the Schur complement of the linearised window onto
/// its active `calib/...` blocks; features eliminated one by one first) or rank -1.
///
/// A sensor whose call throws is marked failed for the window (logged, in WindowRecord.failed,
/// absent from its topology; the factors it added in that emit() are rolled back); the others
/// go on. Blocks are registered on the Problem when a factor first uses them; their registry
/// status (constant or not) is re-applied before each solve.
///
/// Lifetime: the registry, the services, the sensors and the policy must outlive the manager.
/// Not thread-safe.
class GraphManager final : public vilog::GraphAccess {
 public:
  GraphManager(StateRegistryImpl& states, const ServiceRegistry& services, GraphOptions options,
               std::shared_ptr<ElasticPolicy> policy, const Logger* log = nullptr);
  ~GraphManager() override;
  GraphManager(const GraphManager&) = delete;
  GraphManager& operator=(const GraphManager&) = delete;

  /// Adds a sensor (already initialised) the window talks to, in the order of calls.
  void addSensor(const std::string& name, std::shared_ptr<SensorPlugin> plugin);

  // --- vilog::GraphAccess ---
  KeyframeId requestNavState(Timestamp t, Timestamp tolerance) override;
  std::vector<KeyframeInfo> keyframes() const override { return keyframes_.all(); }
  std::optional<KeyframeInfo> keyframe(KeyframeId id) const override {
    return keyframes_.find(id);
  }
  bool isActive(FactorId id) const override { return factors_.isActive(id); }
  bool isDegraded(const std::string& sensor, KeyframeId keyframe) const override;
  /// See GraphAccess: recorded in this window's WindowRecord::degenerate (once per frame).
  void flagDegenerate(const std::string& sensor, KeyframeId keyframe,
                      double smallest_eigenvalue) override;
  std::optional<CalibrationObservability> calibrationObservability(
      const std::string& sensor) const override;
  WorldFrame worldFrame() const override { return world_; }
  /// See GraphAccess: refused once the world is ENU, for a rotation not about z (by more than
  /// 1e-9 rad), a non-finite T, or while a plugin's prior on a nav block is in the window.
  bool transformWorld(const Pose& T_new_old, const GeodeticPoint& enu_origin) override;
  bool declareWorldEnu(const GeodeticPoint& enu_origin) override;

  /// The world-frame changes accepted since the last call (oldest first), for the outputs:
  /// poses written before a change are re-expressed so that the whole trajectory is in one frame.
  std::vector<Pose> takeWorldTransforms();

  // --- the run loop ---
  /// Makes a keyframe at `stream_time` when the schedule says so (protocol item 3). Returns
  /// the new keyframe, or kNoKeyframe.
  KeyframeId scheduleKeyframe(Timestamp stream_time);
  /// Whether a window should be solved now: keyframes were made since the last solve and the
  /// newest is at or before `stream_time` and every sensor's readyUntil() (sensors failed in
  /// this window excepted).
  bool readyToSolve(Timestamp stream_time);
  /// The run loop's test, made before the measurement stamped `next_stamp` is handed out:
  /// readyToSolve(stream_time), but only once the stream moves past `stream_time`, so that every
  /// measurement stamped at the newest keyframe's own time (a GNSS fix on the IMU's sample grid,
  /// a camera triggered by the IMU) is in its window whatever order the source gave equal stamps
  /// in (protocol item 2).
  bool readyToSolveBefore(Timestamp next_stamp, Timestamp stream_time);
  /// Whether keyframes were made since the last solve.
  bool hasPendingKeyframes() const;
  /// Solves one window (see the class comment) and returns its record.
  WindowResult solveWindow();
  /// A measurement of `sensor` stamped `stamp` was handed to it (the run loop): its period
  /// feeds the sensor's default expected gap (SensorPlugin::expectedGap).
  void noteMeasurement(const std::string& sensor, Timestamp stamp);
  /// The gap a sensor may be silent before the newest keyframe and still be active: its
  /// plugin's expectedGap(), or 1.5 × its measured period (0 before two measurements).
  Timestamp expectedGap(const std::string& sensor) const;
  /// Marks a sensor failed for the coming window (its consume() threw, say), with the reason.
  void markFailed(const std::string& sensor, const std::string& reason);

  /// The current estimate of every keyframe of the window, oldest first.
  std::vector<KeyframeEstimate> windowEstimates() const;

  // --- kernel and tests ---
  /// Adds a factor on behalf of `owner` (WindowBatch::add). Throws std::invalid_argument for a
  /// null factor, an unknown or marginalised block. A factor object that was culled comes back
  /// inactive (sticky culling; logged).
  FactorId addFactor(const std::string& owner, std::shared_ptr<const Factor> factor);
  /// Retires a factor `owner` added (WindowBatch::retire); anything else is logged and ignored.
  void retireFactor(const std::string& owner, FactorId id);
  const FactorSet& factors() const { return factors_; }
  /// The newest marginalisation prior, or nullptr. (There is one prior unless a marginalised
  /// keyframe was not connected to the previous prior: then each stays, none is lost.)
  std::shared_ptr<const MarginalizationPrior> prior() const;
  /// The ids of the active marginalisation priors, oldest first.
  std::vector<FactorId> priorIds() const;
  ceres::Problem& problem();
  const GraphOptions& options() const { return options_; }
  /// Keyframes made so far (the window's and those that left it).
  KeyframeId keyframesCreated() const { return keyframes_.created(); }
  /// Windows solved so far.
  std::int64_t windowsSolved() const { return window_index_; }

 private:
  struct Sensor {
    std::string name;
    std::shared_ptr<SensorPlugin> plugin;
    Modality modality = 0;
    MeasurementPeriod period;
  };

  // Calls `call(plugin)` on every sensor not failed in this window, through callPlugin; a sensor
  // whose call throws is marked failed (the others go on).
  template <class Call>
  void callEachSensor(const char* what, Call&& call);
  KeyframeId createKeyframe(Timestamp t);
  void notifyKeyframe(const KeyframeInfo& info);
  void removeActiveFactor(FactorId id, FactorExit why);
  void registerBlock(const std::string& name);
  void removeBlock(const std::string& name);
  void reapplyStatus();
  /// Runs LM; true when Ceres stopped on a tolerance (converged), not on the iteration cap.
  bool runSolver(int iterations);
  /// The policy's decision applied. Returns the number of factors removed; `largest_judged_d2`
  /// gets the largest D of the factors the policy judged and kept.
  int cull(WindowRecord& record, double& largest_judged_d2);
  void marginalizeOldest(WindowResult& result);
  void computeObservability(WindowRecord& record);
  void countFactors(std::map<Modality, int>& counts) const;
  std::string topologyOfNewest() const;
  void fail(const std::string& sensor, Modality modality, const std::string& reason);
  void warn(const std::string& message) const;
  void debug(const std::string& message) const;
  KeyframeEstimate estimateOf(const KeyframeInfo& info) const;

  StateRegistryImpl& states_;
  const ServiceRegistry& services_;
  GraphOptions options_;
  std::shared_ptr<ElasticPolicy> policy_;
  const Logger* log_;
  std::vector<Sensor> sensors_;
  // The first stage's robust loss on the judged factors (GraphOptions::first_stage_huber):
  // one wrapper shared by their residual blocks, switched between the Cauchy loss and none
  // (declared before problem_, which uses it without owning it).
  std::unique_ptr<ceres::LossFunction> first_stage_loss_;
  std::unique_ptr<ceres::LossFunctionWrapper> judged_loss_;
  std::unique_ptr<ceres::Problem> problem_;
  KeyframeSet keyframes_;
  FactorSet factors_;
  std::set<std::string> in_problem_;
  std::int64_t window_index_ = 0;
  KeyframeId newest_solved_ = kNoKeyframe;
  std::size_t keyframes_at_last_solve_ = 0;
  KeyframeId created_at_last_solve_ = 0;
  Timestamp last_motion_check_ = 0;
  std::set<std::string> failed_;
  std::vector<Modality> failed_modalities_;
  std::vector<Pose> world_transforms_;
  WorldFrame world_;
  // This window's calibration observability, and the manifolds that hold its unobservable
  // directions (alive while the problem uses them: replaced at the next window).
  std::vector<SensorObservability> observability_;
  std::vector<std::unique_ptr<ceres::Manifold>> held_manifolds_;
  // Frames declared degraded (keyframe, sensor), kept until the keyframe leaves the window.
  std::set<std::pair<KeyframeId, std::string>> degraded_;
  // Frames flagged degenerate (keyframe, sensor), kept until the keyframe leaves the window, and
  // those flagged since the last window's record (its `degenerate`).
  std::set<std::pair<KeyframeId, std::string>> degenerate_;
  std::vector<DegradedPair> degenerate_this_window_;
};

}  // namespace vilog::kernel
