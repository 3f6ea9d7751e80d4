#pragma once
#include <cstdint>
#include <string>

#include "scenario.h"

namespace vilog::sim {

/// The `file` scenario: a recorded trajectory — `tum` (t x y z qx qy qz qw), `euroc` (the ASL
/// ground-truth CSV: t_ns, p, q_w q_x q_y q_z, ...) or `urbannav` (the UrbanNav SPAN ground-truth
/// text: UTC, week, SOW, lat and lon in D M S, height, body velocity and acceleration, roll,
/// pitch, heading in degrees, Q) — resampled uniformly (the median interval, clamped to
/// [5 ms, 1 s]; linear in position, slerp in orientation) and used as the control points of the
/// cubic B-spline, so its derivatives give consistent IMU readings. The body is the file's pose
/// frame (R_v_b = I). For urbannav, positions are ENU around the first fix and the attitude is
/// taken as yaw = 90° − heading, pitch, roll (an approximation of SPAN's convention). The
/// scene: the ground 1.5 m below the lowest pose and boxes on a 30 m grid kept ≥ 6 m away from
/// the path. duration_s ≤ 0 means the whole file.
Scenario makeFileScenario(const std::string& path, const std::string& format, double duration_s,
                          std::uint64_t seed);

}  // namespace vilog::sim
