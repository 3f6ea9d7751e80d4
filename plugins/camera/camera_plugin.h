#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "camera_options.h"
#include "reprojection_factor.h"
#include "vilog/sensor_plugin.h"
#include "vilog/services/depth_provider.h"

namespace vilog::camera {

/// The `camera` sensor plugin (modality V): inverse-depth features observed in camera keyframes
/// (reprojection factors, eq. 6–8), with the camera-IMU extrinsic and the time offset estimated
/// online. Input: feature frames (tracks with ids, distorted pixels, pixel velocities), as the
/// simulator gives them, or images, which the plugin's own front end turns into feature frames
/// (FeatureTracker, feature_tracker.h: Shi–Tomasi corners, pyramidal KLT with a
/// forward-backward check, RANSAC on undistorted points with a fundamental matrix or, on planar
/// scenes, a homography, a min-distance mask; options `tracker.*`). Either way the same frames
/// reach the estimation below.
///
/// Frames: every feature is checked (finite, inside the image, undistortable) and undistorted
/// to normalised coordinates; its pixel velocity goes through the inverse distortion Jacobian;
/// its whitening is that Jacobian over pixel_sigma_px. Every `keyframe_every`-th frame with
/// features asks for the keyframe at t_stamp + δt₀, δt₀ the offset estimate when asked (the
/// newest keyframe's, per keyframe); the factor compensates δt − δt₀ (ReprojectionFactor), with
/// δt₀ = t_kf − t_stamp of the keyframe it got (a reused keyframe is off by up to
/// keyframe_tolerance_s). A
/// frame whose keyframe cannot be had yet waits (a few; older ones are dropped). The other
/// frames carry nothing the estimator uses (the tracks' ids already link the keyframes).
///
/// Features: a track seen on two or more camera keyframes of the window is triangulated from
/// the current pose estimates (triangulateConsistent(): the rays that agree — a wrong
/// observation, a tracker's jump or a wrong frame, is left out — none on a degraded frame, the
/// parallax at least min_parallax_deg, in front of every camera by min_depth_m, nearer than
/// max_depth_m in its anchor); then block feat/<name>/<track id> (λ = 1/Z in the anchor's
/// camera frame) is created, anchored at its first agreeing keyframe (the observations before
/// it are dropped), with one factor per later observation, agreeing or not (belonging to that
/// observing keyframe: the policy judges it). Later observations add factors as they come. A factor culled by the
/// policy is not offered again; a degraded frame gets none.
///
/// LiDAR depth (depth_prior, DESIGN.md services): when a `depth_provider` is offered (looked up
/// at the first feature, after every sensor initialised), a track with two observations on
/// non-degraded keyframes first asks it along its oldest observation's ray (compensated as the
/// factor does, through the current T_b_c), on the map of that keyframe or, since the LiDAR's
/// keyframes are not the camera's, of the window keyframe nearest to it in time within
/// depth_prior_max_gap_s (the ray put there through the current pose estimates). An answer
/// within [min_depth_m, max_depth_m], with σ_Z/Z ≤ DepthPriorFactor::kMaxRelativeSigma, whose
/// point at least one later observation agrees with (the triangulation's gate) creates the
/// feature anchored there, λ = 1/Z, with a DepthPriorFactor (the service's σ, with
/// depth_prior_bearing_sigma_deg's t·σ_θ·tan(incidence) added in quadrature, along the ray to Z) and its reprojection factors, without needing parallax; anything else falls back to the
/// triangulation below (in the same emit). With no provider, or depth_prior false, nothing of
/// this runs: the estimate is the triangulation's alone.
///
/// When a feature's anchor leaves the window it is either re-anchored or marginalised, never
/// both: re-anchored (at its oldest observation whose factor is active, λ re-expressed there
/// from the current estimate, every factor retired and re-made from the new anchor; the leaving
/// observation's information is dropped, not counted twice) when its track is still seen on
/// the newest camera keyframe and two observations with active factors stay; otherwise
/// marginalised with all its factors and retired (its track id is not used again). A depth
/// prior is dropped (retired) at re-anchoring (the issue allows it: it was cast from the old
/// anchor's map, which leaves), and goes with the feature when it is marginalised.
///
/// Calibration: `calib/<name>/extrinsic` (T_b_c) with its prior once (ExtrinsicPrior). The offset
/// (when estimated) is one block calib/<name>/dt/<kf> per camera keyframe, initialised at the
/// newest estimate, with the first one's prior (ScalarPrior) and a random walk between
/// consecutive ones (OffsetRandomWalk, dt_random_walk_sigma); a keyframe's offset leaves the
/// window marginalised with it. With dt_mode: shared, one block calib/<name>/dt and its prior.
/// report(): `<name>.extrinsic` [x, y, z, qx, qy, qz, qw] (T_b_c), `<name>.dt_s` (the newest
/// camera keyframe's offset), `<name>.features` (feature blocks in the window) and
/// `<name>.factors_made` (observations that got a reprojection factor since the start, each
/// once: a factor re-made at re-anchoring is not counted again; the denominator of a culled
/// share), `<name>.features_made` (feature blocks created since the start),
/// `<name>.depth_priors` (features in the window holding an active depth prior) and
/// `<name>.depth_priors_made` (depth priors made since the start). `feature_log` (evaluation):
/// one CSV line a feature as its anchor leaves (before re-anchoring or marginalisation):
///   id,anchor_stamp_ns,x,y,lambda,lambda_made,prior_z_m,prior_sigma_m,prior_gap_s
/// (x, y the anchor's compensated ray; prior_gap_s the answering map's keyframe time minus the
/// anchor's; the prior's columns 0 for an anchor without one, as after a re-anchoring; the true depth follows from the simulator's track file).
class CameraPlugin final : public SensorPlugin {
 public:
  CameraPlugin();
  ~CameraPlugin() override;

  ParamSchema parameters() const override { return cameraParameters(); }
  std::string exampleParameters() const override { return cameraExampleParameters(); }
  void configure(const YAML::Node& params, const PluginContext& context) override;

  Modality modality() const override { return modality::kVisual; }
  void initialize(const SensorContext& context) override;
  /// An Image (mono or BGR: through the tracker into a FeatureFrame) or a FeatureFrame; any
  /// other payload throws InputError, and so does an image that does not fit the intrinsics
  /// (size), is empty or whose step or data are short (naming its stamp). A frame whose stamp is not after the
  /// previous one's is dropped with a warning naming its stamp; features with a non-finite
  /// pixel or velocity, outside the image, repeated ids or not undistortable are dropped (one
  /// warning a frame). An empty frame (darkness) is accepted and requests nothing.
  void consume(const MeasurementData& measurement) override;
  /// Up to the oldest frame waiting for its keyframe (its time t_stamp + δt₀ minus 1 ns): the
  /// IMU did not reach it when the frame came. A waiting frame asks again at every consume()
  /// (an empty frame's too) and every onKeyframe(): in darkness or a loss no frame with
  /// features comes, and the kernel's own keyframes (estimator.keyframe.max_interval_s) let it
  /// through, so the windows go on (IMU only) instead of waiting for the camera to return.
  Timestamp readyUntil() const override;
  void onKeyframe(const KeyframeInfo& keyframe) override;
  /// 1.5 × the camera keyframes' spacing (keyframe_every / rate_hz), not the frames': only
  /// every keyframe_every-th frame carries factors, and a keyframe of another sensor between two
  /// camera keyframes must not make the camera look inactive.
  Timestamp expectedGap() const override {
    return fromSeconds(1.5 * options_.keyframe_every / options_.rate_hz);
  }
  void emit(WindowBatch& batch) override;
  void onMarginalize(MarginalizationBatch& batch) override;
  std::vector<ReportValue> report() const override;

  const CameraOptions& options() const { return options_; }
  /// Feature blocks (triangulated tracks) in the window.
  std::size_t featureCount() const;

 private:
  // One feature of a frame, undistorted.
  struct FrameFeature {
    std::uint64_t id = 0;
    Eigen::Vector2d xy = Eigen::Vector2d::Zero();
    Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
    Eigen::Matrix2d sqrt_information = Eigen::Matrix2d::Identity();
  };
  struct PendingFrame {
    Timestamp stamp = 0;
    double dt0_s = 0.0;  // the offset estimate when it was queued: its keyframe is asked there
    std::vector<FrameFeature> features;
  };
  // A camera keyframe of the window.
  struct CameraKeyframe {
    Timestamp stamp = 0;  // the keyframe's, IMU clock
    double dt0_s = 0.0;
  };
  // One observation of a track on a camera keyframe.
  struct TrackObservation {
    ReprojectionFactor::Observation observation;
    Eigen::Matrix2d sqrt_information = Eigen::Matrix2d::Identity();
    Timestamp stamp = 0;
    bool offered = false;       // a factor was made for it (or it is the anchor)
    bool made = false;          // a factor was made for it once (counted in factors_made_)
    std::optional<FactorId> factor;
  };
  struct Track {
    std::map<KeyframeId, TrackObservation> observations;
    bool has_block = false;
    KeyframeId anchor = kNoKeyframe;
    KeyframeId last_keyframe = kNoKeyframe;
    std::optional<FactorId> depth_prior;  // its DepthPriorFactor, until re-anchored
    double lambda_made = 0.0;             // λ at creation (feature_log)
    double prior_z_m = 0.0, prior_sigma_m = 0.0;  // the depth prior's (0: none)
    double prior_gap_s = 0.0;  // the map's keyframe time minus the anchor's
  };

  void warn(const std::string& message) const;
  void consumeFrame(const FeatureFrame& frame);
  void processPending();
  void registerFrame(KeyframeId kf, Timestamp kf_stamp, const PendingFrame& frame, double dt_requested);
  void tryTriangulate(std::uint64_t id, Track& track, WindowBatch& batch);
  // The depth service's feature (depth_prior): true when it made the block.
  bool tryDepthPrior(std::uint64_t id, Track& track, const std::vector<KeyframeId>& order,
                     WindowBatch& batch);
  const DepthProvider* depthProvider();
  void addFactor(std::uint64_t id, Track& track, KeyframeId j, WindowBatch& batch);
  bool reanchor(std::uint64_t id, Track& track, MarginalizationBatch& batch);
  ReprojectionFactor::Calibration calibrationFor(KeyframeId i, KeyframeId j) const;
  Pose currentTbc() const;
  double currentDt() const;
  double dtOf(KeyframeId kf) const;
  // An observation's normalised ray compensated to the keyframe's current offset (eq. 8), as
  // the reprojection factor sees it.
  Eigen::Vector2d compensatedXy(KeyframeId kf, const TrackObservation& obs) const;
  // The feature block feat/<name>/<id> anchored at `anchor` with inverse depth `lambda`, and the
  // track's record of it; false when the block exists already.
  bool createFeature(std::uint64_t id, Track& track, KeyframeId anchor, double lambda);
  std::optional<Pose> poseOf(KeyframeId kf) const;
  std::string featureBlock(std::uint64_t id) const;

  CameraOptions options_;
  std::string name_ = "camera";
  const Logger* log_ = nullptr;
  SensorContext context_;
  std::deque<PendingFrame> pending_;
  std::map<KeyframeId, CameraKeyframe> keyframes_;
  std::map<std::uint64_t, Track> tracks_;
  std::set<std::uint64_t> retired_;
  std::vector<std::shared_ptr<const Factor>> waiting_factors_;  // offset priors, to the next emit
  KeyframeId newest_keyframe_ = kNoKeyframe;
  std::optional<Timestamp> last_stamp_;
  std::unique_ptr<FeatureTracker> tracker_;  // made on the first image
  std::optional<Timestamp> last_image_stamp_;
  long frames_with_features_ = 0;
  long factors_made_ = 0;
  long features_made_ = 0;
  long depth_priors_made_ = 0;
  std::shared_ptr<DepthProvider> depth_provider_;
  bool depth_provider_looked_up_ = false;
  std::unique_ptr<std::ofstream> feature_log_;
  bool processing_pending_ = false;
  bool priors_emitted_ = false;
  double last_dt_s_ = 0.0;  // the offset of the last camera keyframe that left
};

}  // namespace vilog::camera
