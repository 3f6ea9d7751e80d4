#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "fault_setup.h"
#include "image_renderer.h"
#include "landmark_patches.h"
#include "ray_caster.h"
#include "sensor_setup.h"
#include "stream_generator.h"
#include "trajectory.h"
#include "world.h"

namespace vilog::sim {

/// What a rendered frame shows of one landmark (a row of `<camera>_image_truth.csv`,
/// docs/dataset_format.md): the landmarks the feature mode would call visible (inside the
/// image and the range limits, not occluded from the optical centre), their exact projection
/// (u, v, distorted px), depth (z in the camera frame, m), flow to the next frame's projection
/// (px; the next frame at its own scene time, whether or not the landmark is visible there; NaN
/// when it projects nowhere) and the pixel velocity (px/s, the time derivative, as the feature
/// mode's velocity_px).
struct LandmarkView {
  std::uint32_t landmark = 0;
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  double depth_m = 0.0;
  Eigen::Vector2d flow_px = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_px_s = Eigen::Vector2d::Zero();
};

/// Rendered images of a camera (`source.camera.output: images`): one 8-bit grayscale frame every
/// 1 / rate on the camera clock, on the feature mode's schedule and clock convention — stamp k
/// is tickStamp(start, k, rate), the frame shows the scene at t_stamp + dt (the truth's dt_s, or
/// a dt_steps offset in force, plus the trigger jitter: the same counter-based draws as the
/// feature mode), no frame in a loss interval, and frames before `begin_ns` (source.start_s)
/// are skipped without being rendered. In a darkness interval the frame is dark: the scene at
/// dark_gain with dark_noise (listed as `darkness` in the fault list, like the feature mode's
/// empty frames). The tracker faults (track_jump, track_switch, wrong_frame, velocity noise)
/// are the feature mode's: a tracker on these images makes its own.
///
/// With `render` false the generator runs the schedule and the truth only (empty image data):
/// what writeExtras needs to list the faults and the truth without rendering again.
class ImageGenerator : public StreamGenerator {
 public:
  ImageGenerator(const CameraSetup& setup, const Trajectory& trajectory, const World& world, const RayCaster& caster,
                 std::shared_ptr<const LandmarkPatches> patches, double duration_s, Timestamp start_ns,
                 Timestamp begin_ns, std::uint64_t seed, const CameraFaults& faults, bool render = true);

  bool next(MeasurementData& out) override;

  /// The landmarks the last frame shows, in id order (computed only after setKeepTruth(true)).
  const std::vector<LandmarkView>& lastTruth() const { return truth_; }
  void setKeepTruth(bool keep) { keep_truth_ = keep; }
  /// The true scene time (s since the scenario start) of the last frame.
  double lastSceneTime() const { return last_t_true_; }

 private:
  // The scene time of frame k (stamp + offset + jitter - start, s) and its schedule time.
  double sceneTime(long long k, double& t_sched) const;
  void computeTruth(double t_true, double t_next);

  CameraSetup setup_;
  const Trajectory& trajectory_;
  const World& world_;
  const RayCaster& caster_;
  std::shared_ptr<const LandmarkPatches> patches_;
  std::unique_ptr<ImageRenderer> renderer_;
  double duration_s_;
  Timestamp start_ns_, begin_ns_;
  std::uint64_t jitter_seed_, noise_seed_;
  CameraFaults faults_setup_;
  bool keep_truth_ = false;
  long long k_ = 0;
  double last_t_true_ = 0.0;
  std::vector<std::uint32_t> candidates_;
  std::vector<LandmarkView> truth_;
};

/// Writes `<directory>/<camera>_image_truth.csv` for the frames of `generator` (a fresh one, run
/// to its end here): header `stamp_ns,landmark,u_px,v_px,depth_m,flow_u_px,flow_v_px,
/// velocity_u_px_s,velocity_v_px_s`, one row per landmark a frame shows, frames in stamp order,
/// numbers in shortest round-trip form.
void writeImageTruth(const std::string& directory, const std::string& camera, ImageGenerator& generator);

}  // namespace vilog::sim
