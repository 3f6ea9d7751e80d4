#pragma once
#include <string>
#include <vector>

#include "vilog/export.h"
#include "vilog/graph_access.h"
#include "vilog/ids.h"
#include "vilog/logger.h"
#include "vilog/measurements/measurement.h"
#include "vilog/plugin.h"
#include "vilog/pose.h"
#include "vilog/service.h"
#include "vilog/state_registry.h"

namespace vilog {

/// What the kernel lends a sensor plugin for its life (from initialize() to destruction).
struct SensorContext {
  /// The sensor's name in the config (`sensors.<name>`), also the owner of its blocks.
  std::string name;
  StateRegistry* states = nullptr;
  GraphAccess* graph = nullptr;
  ServiceRegistry* services = nullptr;
  const Logger* log = nullptr;
};

/// One named value a sensor reports of what it estimated (calibration.csv, summary.json):
/// e.g. {"cam0.dt_s", {0.0123}} or {"lidar0.T_b_l", {px, py, pz, qx, qy, qz, qw}}.
struct ReportValue {
  std::string key;
  std::vector<double> values;
};

/// A sensor modality: front end (de-skew, features, tracking, ENU conversion), its calibration
/// states and its factors. The kernel calls, in this order:
///   configure() once; initialize() once, before any data (create calibration blocks, offer
///   services); then, interleaved in time order: consume() for each of its measurements,
///   onKeyframe() for every new keyframe (whoever asked for it), emit() once a window when every
///   active sensor is readyUntil() the newest keyframe, onMarginalize() when the oldest
///   keyframe leaves; report() after each window; onWorldTransform() when the world frame changes.
/// Exceptions thrown while running mark the modality failed for that window; the others go on.
class VILOG_API SensorPlugin : public Plugin {
 public:
  ~SensorPlugin() override;

  /// The letter of the factors this sensor makes (modality::kImu, kVisual, kLidar, kGnss, ...).
  virtual Modality modality() const = 0;

  /// Creates the calibration blocks, looks up or offers services. The context stays valid.
  virtual void initialize(const SensorContext& context) = 0;

  /// One measurement of this sensor, in non-decreasing stamp order. Bad data (NaN, a stamp
  /// going back) is dropped with a warning naming the stamp, or throws InputError.
  virtual void consume(const MeasurementData& measurement) = 0;

  /// Everything this sensor will ever say about times up to the returned one (IMU clock) has
  /// been consumed: a window whose newest keyframe is at or before it can be solved.
  virtual Timestamp readyUntil() const = 0;

  /// How long this sensor may be silent before the newest keyframe and still count as active in
  /// a window's topology (DESIGN.md, graph manager): a sensor is active while it has a surviving
  /// factor on a keyframe no older than this before the newest keyframe. 0 (the default): 1.5 ×
  /// the sensor's measurement period as the kernel measures it (the median spacing of the stamps
  /// it consumed), so a 1 Hz GNSS stays active between its fixes under 10 Hz keyframes.
  virtual Timestamp expectedGap() const { return 0; }

  /// The world frame changed (GraphAccess::transformWorld: the GNSS heading alignment): x_new =
  /// T_new_old · x_old. Called once per change, before the next emit(), on every sensor (the one
  /// that asked included). Re-express whatever is kept in world coordinates (a block, a cached
  /// position); what lives in a keyframe's or the body frame is untouched by a world change.
  virtual void onWorldTransform(const Pose& T_new_old) {}

  /// A keyframe was created at `stamp`.
  virtual void onKeyframe(const KeyframeInfo& keyframe) {}

  /// Hands this window's new factors (and retirements) to the graph.
  virtual void emit(WindowBatch& batch) = 0;

  /// The oldest keyframe leaves the window: re-anchor or name for marginalisation every block
  /// this sensor owns that is anchored there (see MarginalizationBatch).
  virtual void onMarginalize(MarginalizationBatch& batch) {}

  /// What the sensor estimated, read after each window.
  virtual std::vector<ReportValue> report() const { return {}; }

  /// How close to 0 every factor of this sensor is (max |e_i|, whitened: in σ) at the truth of a
  /// noise-free simulation whose true time offsets are 0: the tolerance of the conformance kit's
  /// `sensor.factors.zero_residual` check (DESIGN.md, "Conformance kit"), where the kit sets every
  /// block a factor names to the simulator's truth. A model exact on noise-free data promises
  /// round-off and the kit's interpolation of the 100 Hz ground truth: the default, 1e-3 σ. A
  /// model with a discretisation error of its own says how large it is (the IMU: pre-integrated
  /// 200 Hz samples). Read by the kit only; the estimator never uses it.
  virtual double truthResidualTolerance() const { return 1e-3; }
};

}  // namespace vilog
