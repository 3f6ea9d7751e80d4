#pragma once
#include <cstdint>
#include <vector>

#include "fault_setup.h"
#include "moving_object.h"
#include "random_stream.h"
#include "ray_caster.h"
#include "sensor_setup.h"
#include "stream_generator.h"
#include "trajectory.h"

namespace vilog::sim {

/// Sweeps of a spinning LiDAR: sweep k starts at k / rate on the LiDAR clock (t_true = t_stamp
/// + dt_s); column j fires at time_offset j / (columns · rate) after the stamp, from the sensor
/// pose T_w_b(t) · T_b_l at that instant (so motion distorts the sweep), azimuth 2π j / columns
/// about the sensor's z axis, one ray per ring (ring 0 the lowest beam). Each return is the
/// first surface within [min_range, max_range] (ray-cast), its range perturbed by Gaussian
/// noise, expressed in the sensor frame at its own time; intensity depends on the surface kind
/// and the incidence angle. No sweep in loss intervals.
///
/// Faults (LidarFaults), listed in faults() per sweep with the indices of the points concerned:
/// `moving_object` (returns from a box crossing the scene, which hides what lies behind it;
/// value: the object's index) and `spurious` (returns whose range is replaced by a uniform one
/// in [min_range_m, max_range_m], decided per ray by counter-based draws of the stream
/// "<lidar>/spurious", so neither the main stream nor the other kind changes); `loss` (each
/// sweep not emitted).
class LidarGenerator : public StreamGenerator {
 public:
  LidarGenerator(const LidarSetup& setup, const Trajectory& trajectory, const RayCaster& caster,
                 double duration_s, Timestamp start_ns, std::uint64_t seed,
                 const LidarFaults& faults = LidarFaults(), double ground_z = 0.0);

  bool next(MeasurementData& out) override;

 private:
  LidarSetup setup_;
  const Trajectory& trajectory_;
  const RayCaster& caster_;
  double duration_s_;
  Timestamp start_ns_;
  RandomStream rng_;
  double spurious_rate_;
  std::uint64_t spurious_seed_;
  std::vector<MovingBox> objects_;
  long long k_ = 0;
  std::vector<Eigen::Vector3d> directions_l_;  // [column][ring]
};

}  // namespace vilog::sim
