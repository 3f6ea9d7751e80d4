#pragma once
#include <cstdint>

#include "scenario.h"

namespace vilog::sim {

/// The `mav` scenario: a micro air vehicle in a courtyard (like NTU VIRAL eee_03): 3 s on the
/// ground, take-off to ~4 m, a figure-eight with climbs and descents, fast yaw turns (up to
/// ~4 rad/s, at random times from the "trajectory" stream), landing, 3 s on the ground. Roll and
/// pitch follow the thrust direction a_w + g, as a multirotor's do. The scene ("world" stream):
/// buildings around a 90 m courtyard, trees and poles inside.
///
/// `attitude_sweep_rad` > 0 adds roll and pitch sweeps of that amplitude while flying (roll
/// period 6 s, pitch 8.3 s, so the two never lock), faded in with the take-off and out with the
/// landing: with ±20° every axis of a camera or LiDAR extrinsic is excited (the thrust-following
/// attitude alone tilts ≤ 6°). The IMU still follows from the trajectory's exact derivatives.
Scenario makeMavScenario(double duration_s, std::uint64_t seed, double attitude_sweep_rad = 0.0);

}  // namespace vilog::sim
