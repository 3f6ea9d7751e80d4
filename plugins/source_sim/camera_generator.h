#pragma once
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "fault_setup.h"
#include "random_stream.h"
#include "ray_caster.h"
#include "sensor_setup.h"
#include "stream_generator.h"
#include "trajectory.h"
#include "world.h"

namespace vilog::sim {

/// Feature frames as a KLT tracker would give them, one every 1 / rate on the camera clock
/// (t_true = t_stamp + dt_s): the landmarks inside the field of view and the range limits, not
/// occluded (a ray cast from the optical centre), projected with the true T_w_b · T_b_c and
/// the pinhole-radtan model, plus pixel noise. A track keeps its id while its landmark stays
/// visible and survives a per-frame death draw (mean length `mean_track_length` frames); a lost
/// landmark may be detected again (new id) after a cooldown. New detections fill the frame up to
/// `max_features`, at least `min_distance_px` from the others. Pixel velocities are the exact
/// time derivative of the true projection plus tracker-like noise. In darkness a frame has no
/// features and every track ends; in a loss interval no frame is emitted.
///
/// Faults (CameraFaults; each kind from its own counter-based stream, so the main stream's
/// draws — track deaths, detection order, pixel noise — are the same with any fault on or off):
/// the frame shows the scene at t_stamp + dt + jitter (dt the truth's, or the dt_steps' in force);
/// on grid frames a track may jump to another visible landmark's pixel for one frame
/// (`track_jump`) or for the rest of its life (`track_switch`: it shows that landmark's
/// projection while the landmark is in front of the camera and inside the image, and is dropped
/// from the frames for the rest of its life once it is not); a grid frame may be a wrong frame.
/// Everything is listed in faults() (kinds: loss, darkness, time_offset, track_jump,
/// track_switch, wrong_frame), and every track's landmark in faults().tracks.
class CameraGenerator : public StreamGenerator {
 public:
  CameraGenerator(const CameraSetup& setup, const Trajectory& trajectory, const World& world,
                  const RayCaster& caster, double duration_s, Timestamp start_ns, std::uint64_t seed,
                  const CameraFaults& faults = CameraFaults());

  bool next(MeasurementData& out) override;

  /// The landmark id (index into World::landmarks) of each feature of the last frame, in order:
  /// the landmark its track follows (a wrong feature shows another one: see faults()).
  const std::vector<std::uint32_t>& lastLandmarkIds() const { return last_landmarks_; }

 private:
  bool observe(const Pose& T_w_c, std::uint32_t landmark, Eigen::Vector2d& uv) const;
  // Projection inside the image and the range limits, occlusion not checked.
  bool inImage(const Pose& T_w_c, std::uint32_t landmark, Eigen::Vector2d& uv) const;
  // A visible landmark other than `self` whose pixel is in [min_px, max_px] from uv (any one
  // >= min_px when none is), chosen by the counter-based draw (seed, a, b); -1 when none.
  std::int64_t pickWrong(const Eigen::Vector2d& uv, std::uint32_t self, double max_px, std::uint64_t seed,
                         std::uint64_t a, std::uint64_t b) const;

  struct Track {
    std::uint64_t id = 0;
    std::int64_t switched_to = -1;  // the landmark a switched track shows
    bool dropped = false;           // a switched track whose landmark left the image
  };

  CameraSetup setup_;
  const Trajectory& trajectory_;
  const World& world_;
  const RayCaster& caster_;
  double duration_s_;
  Timestamp start_ns_;
  RandomStream rng_;
  CameraFaults faults_setup_;
  std::uint64_t jitter_seed_, track_seed_, frame_seed_, velocity_seed_;
  long long k_ = 0;
  std::uint64_t next_track_id_ = 1;
  std::unordered_map<std::uint32_t, Track> tracks_;          // landmark → live track
  std::unordered_map<std::uint32_t, long long> cooldown_;    // landmark → first frame it may return
  std::vector<std::uint32_t> candidates_;
  std::vector<std::uint32_t> last_landmarks_;
  std::vector<std::pair<std::uint32_t, Eigen::Vector2d>> visible_;
};

}  // namespace vilog::sim
