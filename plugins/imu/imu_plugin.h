#pragma once
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "imu_factor.h"
#include "imu_noise.h"
#include "imu_propagator.h"
#include "motion_onset.h"
#include "static_initializer.h"
#include "vilog/sensor_plugin.h"

namespace vilog::imu {

/// The `imu` sensor plugin (modality I): validates the IMU readings, initialises the
/// navigation state (a static start detected from the data, or a configured initial state),
/// offers the ImuPropagation service (ImuPropagator; not thread-safe, as the SDK says: its
/// const calls update a cache), and makes the pre-integration factors of the window
/// (docs/estimator_protocol.md, item 6):
///   - one ImuFactor between each pair of consecutive keyframes that has none yet, at the
///     current bias estimate of the older keyframe;
///   - when a keyframe is inserted inside a pair, that pair's factor is retired and the two
///     halves are added;
///   - when a keyframe's bias estimate moved further from a factor's linearisation biases
///     than `reintegrate_bias_threshold` (largest component), the factor is re-integrated at
///     the new biases (retired and replaced);
///   - once, the initial prior (ImuPriorFactor, modality P) on the first keyframe;
///   - after a detected static start, a ZeroVelocityFactor on each keyframe before the onset
///     of motion (MotionOnsetDetector), so that the rest is not dead-reckoned into a drift, and
///     a ZeroRotationFactor between each two consecutive such keyframes (the gyro bias).
/// The nav blocks are the kernel's: onMarginalize() names nothing; it forgets the leaving
/// keyframe and its factors (the kernel marginalises them) and the readings before the new
/// oldest keyframe.
class ImuPlugin final : public SensorPlugin {
 public:
  /// The effective configuration (defaults as declared by parameters()).
  struct Options {
    std::optional<double> rate_hz;
    ImuNoise noise;
    StaticInitializer::Options static_init;
    /// A configured initial state (at the first reading) instead of static detection.
    std::optional<NavState> initial_state;
    double reintegrate_accel = 0.05;  // m/s²
    double reintegrate_gyro = 0.005;  // rad/s
    ImuPriorFactor::Sigmas prior;
    /// Zero-velocity updates during the static start (only with static detection).
    struct ZeroVelocity {
      bool enabled = true;
      double sigma_mps = 0.005;
      double sigma_rad = 2e-5;
      MotionOnsetDetector::Options detector;
    } zero_velocity;
  };

  ImuPlugin();
  ~ImuPlugin() override;

  ParamSchema parameters() const override;
  std::string exampleParameters() const override;
  void configure(const YAML::Node& params, const PluginContext& context) override;

  Modality modality() const override { return modality::kImu; }
  void initialize(const SensorContext& context) override;
  void consume(const MeasurementData& measurement) override;
  /// The newest valid reading consumed (its data is complete up to there), from the first
  /// reading on. The service's coveredUntil() is the same once the initial state exists, and
  /// kTimestampMin before (during a static start the readings are in, but nothing propagates).
  Timestamp readyUntil() const override;
  void onKeyframe(const KeyframeInfo& keyframe) override;
  void emit(WindowBatch& batch) override;
  void onMarginalize(MarginalizationBatch& batch) override;
  std::vector<ReportValue> report() const override;
  /// The conformance kit's tolerance at the simulator's truth (SensorPlugin): 0.2 σ, the
  /// mid-point pre-integration of noise-free 200 Hz samples between keyframes (its own unit test
  /// asserts the same bound). configs/conformance/imu.yaml's drive stays near 0.06 σ; a sharp
  /// turn at 8 m/s (8 m/s² of centripetal acceleration built up within 0.1 s) reaches 3 σ: the
  /// discretisation is the model's, so the fixture's motion is gentle.
  double truthResidualTolerance() const override { return 0.2; }

  const Options& options() const { return options_; }
  /// The propagation service this plugin offers.
  const std::shared_ptr<ImuPropagator>& propagator() const { return propagator_; }
  /// How many factors were re-integrated because the bias moved.
  int reintegrations() const { return reintegrations_; }
  /// The end of the static start, once motion was detected.
  std::optional<Timestamp> motionOnset() const;
  /// How many zero-velocity factors were added.
  int zeroVelocityFactors() const { return zero_velocity_added_; }
  /// The live IMU factors, keyed by (i, j).
  std::map<std::pair<KeyframeId, KeyframeId>, FactorId> factorIds() const;

 private:
  struct Edge {
    FactorId id = 0;
    std::shared_ptr<const ImuFactor> factor;
  };
  void warn(const std::string& message) const;
  std::shared_ptr<const ImuFactor> makeFactor(const KeyframeInfo& a, const KeyframeInfo& b) const;
  void emitZeroVelocity(const std::vector<KeyframeInfo>& keyframes, WindowBatch& batch);

  Options options_;
  std::string name_ = "imu";
  std::string config_path_ = "imu";
  const Logger* log_ = nullptr;
  SensorContext context_;
  std::shared_ptr<ImuPropagator> propagator_;
  std::optional<StaticInitializer> initializer_;
  std::optional<Timestamp> last_stamp_;
  std::map<std::pair<KeyframeId, KeyframeId>, Edge> edges_;
  std::set<std::pair<KeyframeId, KeyframeId>> removed_;
  bool prior_added_ = false;
  int reintegrations_ = 0;
  std::optional<MotionOnsetDetector> onset_;
  std::set<KeyframeId> zero_velocity_decided_;  // keyframes given a ZUPT, or found moving
  std::set<KeyframeId> at_rest_;                // keyframes given a ZUPT
  std::set<std::pair<KeyframeId, KeyframeId>> zero_rotation_pairs_;
  int zero_velocity_added_ = 0;
};

}  // namespace vilog::imu
