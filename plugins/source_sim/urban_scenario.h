#pragma once
#include <cstdint>

#include "scenario.h"
#include "speed_profile.h"

namespace vilog::sim {

/// The knobs of the `urban` scenario (defaults give ~1.5 km in 1200 s with street00's speed).
struct UrbanOptions {
  double duration_s = 1200.0;
  double speed_scale = 1.0;
  SpeedProfile speed;
  int blocks = 8;                  // the route stays on the streets of blocks × blocks
  double block_pitch_m = 100.0;    // street centreline spacing
  double street_width_m = 20.0;    // kerb to kerb (plus sidewalks)
  double corner_radius_m = 8.0;
  double imu_height_m = 0.852;     // i2Nav-Robot: IMU above the floor (odo_lever z)
  double open_block_ratio = 0.1;   // blocks without buildings, besides the open stretch
  double facade_landmark_density = 0.08;  // per m²
  double ground_landmark_density = 0.02;  // per m² of street
  bool corridor = false;           // the degenerate corridor (corridor.h), opt-in
};

/// Builds the `urban` scenario: a ground vehicle on a random route through a grid of city blocks
/// (random stream "trajectory"), its forward speed the given profile (clamped at 0, ×
/// speed_scale), heading along the path tangent, rounded corners, small roll and pitch from road
/// camber, grade and the vehicle's own accelerations; a scene (random stream "world") of boxes
/// along the streets, poles and trees on the sidewalks, some empty blocks and one long open
/// stretch on the route (both sides empty: LiDAR degeneracy), landmarks on facades, trees, poles
/// and the road. With `corridor`, the route also drives through the degenerate corridor of
/// corridor.h (placed from 30 % of the route on; the walk then avoids the streets it closes),
/// on a grid of at least 12 × 12 blocks, so that a perpendicular street always has room for it.
Scenario makeUrbanScenario(const UrbanOptions& options, std::uint64_t seed);

}  // namespace vilog::sim
