#pragma once
#include <cstdint>
#include <unordered_map>
#include <vector>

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
/// time derivative of the true projection. In darkness a frame has no features and every track
/// ends; in a loss interval no frame is emitted.
class CameraGenerator : public StreamGenerator {
 public:
  CameraGenerator(const CameraSetup& setup, const Trajectory& trajectory, const World& world,
                  const RayCaster& caster, double duration_s, Timestamp start_ns, std::uint64_t seed);

  bool next(MeasurementData& out) override;

  /// The landmark id (index into World::landmarks) of each feature of the last frame, in order.
  const std::vector<std::uint32_t>& lastLandmarkIds() const { return last_landmarks_; }

 private:
  bool observe(const Pose& T_w_c, std::uint32_t landmark, Eigen::Vector2d& uv) const;

  struct Track {
    std::uint64_t id = 0;
  };

  CameraSetup setup_;
  const Trajectory& trajectory_;
  const World& world_;
  const RayCaster& caster_;
  double duration_s_;
  Timestamp start_ns_;
  RandomStream rng_;
  long long k_ = 0;
  std::uint64_t next_track_id_ = 1;
  std::unordered_map<std::uint32_t, Track> tracks_;          // landmark → live track
  std::unordered_map<std::uint32_t, long long> cooldown_;    // landmark → first frame it may return
  std::vector<std::uint32_t> candidates_;
  std::vector<std::uint32_t> last_landmarks_;
};

}  // namespace vilog::sim
