#pragma once
#include <Eigen/Core>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "enu_converter.h"
#include "heading_alignment.h"
#include "vilog/sensor_plugin.h"

namespace vilog::gnss {

/// The `gnss` sensor plugin (modality G): GNSS position fixes as lever-arm position factors
/// (eq. 14) in the local ENU world frame.
///
/// Front end (consume): each fix is checked (status 0, a non-finite or out-of-range
/// latitude/longitude/height, a covariance that is not finite, symmetric and positive definite,
/// or a stamp older than the previous fix's → dropped with a warning naming the stamp),
/// converted to ENU with GeographicLib (origin configured, or the first fix), its covariance
/// floored at `min_sigma_m` along every principal direction, and mapped to the IMU clock,
/// t_true = stamp + dt_s.
///
/// Timing: each fix gets the keyframe AT t_true through GraphAccess::requestNavState(t_true,
/// keyframe_tolerance_s) (a keyframe between existing ones if need be). kNoKeyframe keeps the
/// fix pending (the IMU is not initialised yet or its data does not reach t_true yet; retried in
/// later consume() and emit() calls) unless t_true is before the window's oldest keyframe, when
/// it is dropped with a warning. A keyframe obtained inside emit() gets its factor one window
/// later: the sensors that emitted before this one (the IMU) have not split their factors
/// across it yet. The retry happens only in consume() and emit() (there is no other hook), so a
/// fix waiting for IMU data holds the window back until the next fix arrives.
///
/// Heading: the IMU initialises with an arbitrary yaw. Until the heading is aligned, fixes with
/// keyframes wait (no factor). Once the pending fixes (and those whose keyframe has already left
/// the window, whose estimated antenna position was recorded in onMarginalize) span
/// `heading_min_track_m` horizontally with at least `heading_min_fixes` of them, the yaw and
/// translation come in closed form (alignHeading: antenna positions p + R·lever from the
/// registry against the fixes' ENU positions, the worst pair dropped while the RMS exceeds
/// `heading_max_rms_m`), and GraphAccess::transformWorld(T_enu_old) re-expresses the estimate in
/// ENU. From then on every fix becomes a factor in the next emit(). The fixes rejected by the
/// fit are dropped (warned). `align_heading: false` declares the estimator's world already ENU.
///
/// readyUntil(): the IMU-clock time of the oldest fix still waiting for its keyframe, or
/// kTimestampMax. Fixes that have a keyframe but wait for the heading do not hold the window
/// back (the alignment needs the windows to be solved).
///
/// Lever arm: constant `lever_arm`, or (`estimate_lever_arm: true`) a Euclidean 3-vector block
/// `calib/<sensor>/lever_arm` owned by the sensor, with a prior of σ `lever_arm_sigma_m` (P).
class GnssPlugin final : public SensorPlugin {
 public:
  /// The effective configuration (defaults as declared by parameters()).
  struct Options {
    Eigen::Vector3d lever_arm = Eigen::Vector3d(0.0, -0.07, -0.365);
    bool estimate_lever_arm = false;
    double lever_arm_sigma_m = 0.1;
    double dt_s = 0.0;
    std::optional<GeodeticPoint> origin;  // nothing: first_fix
    double keyframe_tolerance_s = 0.005;
    bool align_heading = true;
    double heading_min_track_m = 20.0;
    int heading_min_fixes = 5;
    double heading_max_rms_m = 3.0;  // dead reckoning over the first 20 m drifts by metres
    double min_sigma_m = 0.01;
  };

  GnssPlugin() = default;

  ParamSchema parameters() const override;
  std::string exampleParameters() const override;
  /// Reads the validated parameters; checks `origin` (first_fix or {lat_deg, lon_deg, h_m})
  /// and throws ConfigError naming `<config_path>.<key>`.
  void configure(const YAML::Node& params, const PluginContext& context) override;

  Modality modality() const override { return modality::kGnss; }
  /// Creates the lever-arm block when it is estimated.
  void initialize(const SensorContext& context) override;
  /// A GnssFix; any other payload throws InputError.
  void consume(const MeasurementData& measurement) override;
  Timestamp readyUntil() const override;
  void emit(WindowBatch& batch) override;
  /// Records the estimated antenna position of unaligned fixes at the leaving keyframe (for the
  /// heading alignment) and drops them as factors.
  void onMarginalize(MarginalizationBatch& batch) override;
  /// `<name>.origin` [lat, lon, h], `<name>.heading_aligned` [0|1], `<name>.heading_yaw_deg`,
  /// `<name>.heading_fit_rms_m` (once aligned), `<name>.lever_arm` (when estimated).
  std::vector<ReportValue> report() const override;

  const Options& options() const { return options_; }
  bool headingAligned() const { return aligned_; }
  /// The yaw of the alignment (rad), 0 before.
  double headingYaw() const { return yaw_rad_; }
  /// Fixes waiting (for their keyframe or for the heading).
  std::size_t pendingCount() const { return pending_.size(); }

 private:
  struct PendingFix {
    Timestamp stamp = 0;   // receiver clock
    Timestamp t_true = 0;  // IMU clock
    Eigen::Vector3d p_enu = Eigen::Vector3d::Zero();
    Eigen::Matrix3d sqrt_information = Eigen::Matrix3d::Identity();
    KeyframeId keyframe = kNoKeyframe;
    // The keyframe was made during emit(): the sensors before this one have emitted already
    // (the IMU factor across it is split only in the next window), so its factor waits a window.
    bool fresh = false;
  };

  void warn(const std::string& message) const;
  void info(const std::string& message) const;
  // Asks the graph for the keyframes of the fixes that have none; drops those before the window.
  // `in_emit`: called from emit() (the keyframes it gets are marked fresh).
  void assignKeyframes(bool in_emit = false);
  // Tries the closed-form heading alignment; true once aligned.
  bool tryAlign();
  // The antenna position of a keyframe's pose block in the current world frame, if live.
  std::optional<Eigen::Vector3d> antennaPosition(KeyframeId kf) const;
  Eigen::Vector3d leverArm() const;
  std::string leverArmBlock() const;

  Options options_;
  std::string name_ = "gnss";
  const Logger* log_ = nullptr;
  SensorContext context_;
  EnuConverter enu_;
  std::deque<PendingFix> pending_;
  std::vector<AlignmentPair> history_;  // unaligned fixes whose keyframe left the window
  std::optional<Timestamp> last_stamp_;
  bool aligned_ = false;
  bool prior_emitted_ = false;
  bool in_request_ = false;
  double yaw_rad_ = 0.0;
  double fit_rms_m_ = 0.0;
  Timestamp dt_ns_ = 0;
  Timestamp tolerance_ns_ = 0;
};

}  // namespace vilog::gnss
