#pragma once
#include <Eigen/Core>
#include <deque>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "correspondence_book.h"
#include "front_end.h"
#include "lidar_depth_provider.h"
#include "lidar_options.h"
#include "plane_association.h"
#include "plane_points.h"
#include "sweep_deskew.h"
#include "vilog/sensor_plugin.h"
#include "vilog/services/imu_propagation.h"

namespace vilog::lidar {

/// The `lidar` sensor plugin (modality L): frame-to-frame point-to-plane factors (eq. 11–13)
/// between LiDAR keyframes, with the LiDAR-IMU extrinsic and time offset estimated online.
///
/// Keyframes: every `keyframe_every`-th sweep asks for the keyframe at its start, t_stamp + δt₀
/// (δt₀ the offset estimate when asked: GraphAccess::requestNavState); the factor compensates
/// δt − δt₀ (LidarPlaneFactor). A sweep whose keyframe cannot be had yet (the IMU is not
/// initialised, or its data does not reach the sweep's start) waits; at most a few wait (the
/// static start would otherwise pile sweeps up), the older are dropped.
///
/// Front end: once the IMU propagation covers the sweep's end (coveredUntil()), the sweep is
/// de-skewed to its start with the current T_b_l (deskewSweep: one navStatesAt() call for its
/// columns; its plane points are de-skewed again before an association once T_b_l has moved by
/// more than 1 mm or 0.01°, redeskewPoint), ranges outside [min_range_m, max_range_m] dropped, voxel-filtered (`voxel_m`) into
/// the keyframe's map (its own LiDAR frame: a world-frame change never touches it), and its plane
/// points extracted (local PCA, neighbours spanning at least two rings). readyUntil() holds a
/// window back while a sweep of one of its keyframes waits for that. The plane points, their
/// flat-patch checks and the window's frame pairs run on `threads` threads (parallel_chunks.h),
/// their results joined in the serial order: the factors do not depend on the thread count.
///
/// Factors: in each emit(), every LiDAR keyframe i of the window is associated against the
/// `pairs_back` LiDAR keyframes before it: its plane points taken through the current T_b_l and
/// poses into j's map, a plane fitted there; at most `max_points_per_pair` correspondences a
/// pair, kept in a CorrespondenceBook keyed by (i, point, j): re-associating a key replaces its
/// factor (retire + add: the frame's N^all does not grow), a culled key never comes back.
/// Correspondences stay fixed through the window's two LM stages.
///
/// Degeneracy: the newest frames' 6 × 6 point-to-plane information on their own pose (rotation
/// scaled by `degenerate_length_m`) with its smallest eigenvalue below
/// `degenerate_min_eigenvalue` flags the frame degenerate (GraphAccess::flagDegenerate;
/// topology.csv), apart from culling.
///
/// Depth service: initialize() offers a LidarDepthProvider as `depth_provider` (unless
/// `depth.offer` is false): depth along a ray of a keyframe whose map this plugin holds, put
/// into b_k with the current T_b_l. With two LiDARs the first in config order offers it and a
/// later one finds the name taken, logs so and offers nothing (its maps are not merged in).
/// The provider is not thread-safe (it reads frames_); the plugin's destructor detaches it, so a
/// consumer still holding it gets nothing rather than a dangling map.
///
/// Calibration: `calib/<name>/extrinsic` (T_b_l) and `calib/<name>/dt` when estimated, each
/// with its initial-guess prior (ExtrinsicPrior, ScalarPrior) added once; the kernel holds what a
/// window cannot observe. report(): `<name>.extrinsic` [x, y, z, qx, qy, qz, qw] (T_b_l),
/// `<name>.dt_s` and `<name>.frames` (LiDAR keyframes with a map in the window).
class LidarPlugin final : public SensorPlugin {
 public:
  LidarPlugin();
  ~LidarPlugin() override;

  ParamSchema parameters() const override { return lidarParameters(); }
  std::string exampleParameters() const override { return lidarExampleParameters(); }
  void configure(const YAML::Node& params, const PluginContext& context) override;

  Modality modality() const override { return modality::kLidar; }
  void initialize(const SensorContext& context) override;
  /// A PointCloud; any other payload throws InputError. A sweep whose stamp is not after the
  /// previous one's, or without a finite point, is dropped with a warning naming its stamp;
  /// non-finite points are dropped.
  void consume(const MeasurementData& measurement) override;
  Timestamp readyUntil() const override;
  void emit(WindowBatch& batch) override;
  void onMarginalize(MarginalizationBatch& batch) override;
  std::vector<ReportValue> report() const override;
  /// At the truth of a noise-free simulation a factor is off by how far its plane, fitted to
  /// j's nearest map points, may lie from the true surface: up to plane_max_distance_m (a fit
  /// straddling two surfaces within that gate), in σ = point_sigma_m; plus the de-skew through
  /// the 200 Hz IMU propagation (well under a millimetre).
  double truthResidualTolerance() const override {
    return options_.plane_max_distance_m / options_.point_sigma_m + 0.01;
  }

  const LidarOptions& options() const { return options_; }
  /// The depth service this plugin made in initialize() (offered or not), nullptr before.
  std::shared_ptr<LidarDepthProvider> depthProvider() const { return depth_; }
  /// LiDAR keyframes with a map (de-skewed and filtered) in the window.
  std::size_t frameCount() const { return frames_.size(); }

 private:
  struct Sweep {
    PointCloud cloud;
    std::vector<std::uint32_t> source;  // each kept point's index in the sweep as received
    KeyframeId keyframe = kNoKeyframe;
    Timestamp keyframe_stamp = 0;
    double dt0_s = 0.0;
  };
  // Where a frame's plane point came from: its index in the sweep as received (factor_log), the
  // point as measured (p_l at its own time) and the body's motion to it from t_k, which
  // re-de-skew it (redeskewPoint) once T_b_l has moved.
  struct PlanePointOrigin {
    std::uint32_t source = 0;
    Eigen::Vector3d p_raw = Eigen::Vector3d::Zero();
    Pose T_bk_b;
  };
  struct Frame {
    KeyframeId keyframe = kNoKeyframe;
    Timestamp stamp = 0;
    double dt0_s = 0.0;
    Eigen::Vector3d omega_meas = Eigen::Vector3d::Zero();  // gyro reading at the keyframe, b
    std::vector<PlanePoint> plane_points;
    std::vector<PlanePointOrigin> plane_origins;  // one a plane point, in their order
    Pose T_b_l_deskew;                        // the T_b_l plane_points are de-skewed with
    Timestamp sweep_stamp = 0;                // the sweep's stamp as received
    std::unique_ptr<PlaneMap> map;
  };

  void warn(const std::string& message) const;
  void debug(const std::string& message) const;
  // Asks for keyframes and de-skews what the IMU covers; stops at the first sweep that waits.
  void processPending();
  // Builds the frame of a de-skewed sweep (de-skewed with T_b_l).
  void buildFrame(const Sweep& sweep, DeskewResult deskewed, const Pose& T_b_l);
  // De-skews the frames' plane points again with the current T_b_l where it moved since.
  void redeskewFrames();
  // Frame i associated against frame j: j's pose, i's LiDAR frame in j's, the correspondences.
  struct PairAssociation {
    const Frame* frame_i = nullptr;
    const Frame* frame_j = nullptr;
    Pose T_w_bj;
    Pose T_lj_li;
    std::vector<PlaneCorrespondence> found;
  };
  // Frame i (with its pose) and its pairs, [begin, end) of the window's PairAssociations.
  struct FramePairs {
    const Frame* frame = nullptr;
    Pose T_w_bi;
    std::size_t begin = 0;
    std::size_t end = 0;
  };
  // Frame i's factors from its pairs' correspondences (through the CorrespondenceBook); flags
  // it degenerate when their information on its pose is.
  void addFactors(const FramePairs& pairs_of_i, const std::vector<PairAssociation>& pairs, const Pose& T_b_l,
                  WindowBatch& batch);
  Pose currentTbl() const;
  double currentDt() const;
  std::optional<Pose> poseOf(KeyframeId kf) const;
  std::shared_ptr<ImuPropagation> propagation() const;

  LidarOptions options_;
  std::string name_ = "lidar";
  const Logger* log_ = nullptr;
  SensorContext context_;
  std::deque<Sweep> pending_;
  std::map<KeyframeId, Frame> frames_;
  std::unique_ptr<CorrespondenceBook> book_;
  FrontEndOptions front_end_;        // from options_, in configure()
  AssociationOptions association_;
  FlatPatchOptions flat_patch_;
  std::optional<Timestamp> last_stamp_;
  long sweeps_seen_ = 0;
  bool priors_emitted_ = false;
  mutable std::shared_ptr<ImuPropagation> propagation_;
  std::shared_ptr<LidarDepthProvider> depth_;
  std::unique_ptr<std::ofstream> factor_log_;  // options_.factor_log
};

}  // namespace vilog::lidar
