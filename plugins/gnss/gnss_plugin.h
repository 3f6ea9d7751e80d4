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
/// converted to ENU with GeographicLib (at the world's origin once the world is ENU, else at the
/// receiver's own: configured, or its first fix; see "World frame"), its covariance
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
/// `heading_max_rms_m`), and GraphAccess::transformWorld(T_enu_old, origin) re-expresses the
/// estimate in ENU at this receiver's origin. From then on every fix becomes a factor in the next
/// emit(). The fixes rejected by the fit are dropped (warned).
///
/// World frame (DESIGN.md, world frame changes): the world is aligned once, and the kernel knows
/// whether it is ENU (GraphAccess::worldFrame()). A receiver asks it in consume() and emit(), and
/// is told of a change in onWorldTransform(): when the world is ENU already (another receiver
/// aligned or declared it) the receiver JOINS it instead of aligning it again: its ENU origin
/// becomes the world's (the fixes still waiting for their keyframe are converted again from
/// their geodetic points), and it never calls transformWorld (a second alignment, fitted on the
/// few fixes of a second receiver, would move the whole estimate by that receiver's lever-arm
/// error). Its fixes become factors from the keyframes after the join on; those on keyframes
/// already in the window are not used: beside the aligning receiver's fixes of the same
/// keyframes, entering all at once, a receiver whose lever arm is off would split the difference
/// with them and the policy would cull both (one at a time, against an estimate the world's
/// fixes hold, its inconsistent fixes are culled alone). A configured origin other than the
/// world's is overridden with a warning naming both. `align_heading: false` says the estimator's
/// world is ENU from the start: the receiver declares it (GraphAccess::declareWorldEnu) at its
/// origin, the configured one in initialize() or else its first valid fix; if the world is ENU
/// at another origin already it joins that origin, with a warning naming both.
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
  /// The world changed: a receiver still waiting for the heading joins the new ENU world (see
  /// the class comment); the receiver whose alignment it is has nothing to re-express (it keeps
  /// no world-frame positions once aligned).
  void onWorldTransform(const Pose& T_new_old) override;
  /// `<name>.origin` [lat, lon, h] (the origin its fixes are converted at: the world's once
  /// joined), `<name>.heading_aligned` [0|1] (its fixes are in the ENU world and become
  /// factors: it aligned the world, declared it, or joined it), `<name>.joined_world` [0|1] (it
  /// joined a world another receiver had aligned or declared: it moved nothing),
  /// `<name>.heading_yaw_deg` and `<name>.heading_fit_rms_m` (only on the receiver whose
  /// alignment was the world transform: one receiver per run), `<name>.lever_arm` (when
  /// estimated).
  std::vector<ReportValue> report() const override;

  const Options& options() const { return options_; }
  /// Its fixes are in the ENU world (aligned, declared or joined).
  bool headingAligned() const { return role_ != WorldRole::kWaiting; }
  /// It joined a world another receiver had aligned or declared.
  bool joinedWorld() const { return role_ == WorldRole::kJoined; }
  /// The yaw of the alignment (rad), 0 before.
  double headingYaw() const { return yaw_rad_; }
  /// Fixes waiting (for their keyframe or for the heading).
  std::size_t pendingCount() const { return pending_.size(); }

 private:
  // How this receiver stands to the world frame.
  enum class WorldRole {
    kWaiting,   // the world is not ENU yet: fixes wait for the heading alignment
    kAligned,   // its heading alignment was the world transform
    kDeclared,  // align_heading: false: it declared the world ENU at its origin
    kJoined,    // the world was ENU (another receiver's) when it looked: it converts at its origin
  };

  struct PendingFix {
    Timestamp stamp = 0;   // receiver clock
    Timestamp t_true = 0;  // IMU clock
    GeodeticPoint geodetic;                           // as received: converted again on a join
    Eigen::Vector3d p_enu = Eigen::Vector3d::Zero();  // at enu_'s origin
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
  // Tries the closed-form heading alignment; true once aligned (or joined, when the graph says
  // the world is ENU already).
  bool tryAlign();
  // While waiting: joins the world if it is ENU already; with align_heading: false declares it
  // at the receiver's origin once that is known.
  void syncWorld();
  // align_heading: false: declares the world ENU at `origin`, or joins the world's origin.
  void declareWorld(const GeodeticPoint& origin);
  // Takes the world's ENU origin (converting the waiting fixes again) and emits from now on.
  void joinWorld(const GeodeticPoint& world_origin);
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
  WorldRole role_ = WorldRole::kWaiting;
  bool prior_emitted_ = false;
  bool in_request_ = false;
  bool in_transform_ = false;  // inside its own transformWorld() call
  double yaw_rad_ = 0.0;
  double fit_rms_m_ = 0.0;
  Timestamp dt_ns_ = 0;
  Timestamp tolerance_ns_ = 0;
};

}  // namespace vilog::gnss
