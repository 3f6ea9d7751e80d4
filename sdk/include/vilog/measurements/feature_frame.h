#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "vilog/time.h"

namespace vilog {

/// One tracked point feature of a camera frame: what a KLT front end outputs.
///   id          track id, stable for the life of the track (a new id when the track restarts).
///   uv          distorted pixel coordinates as measured, px.
///   velocity_px pixel velocity (du/dt, dv/dt), px/s, for time-offset compensation.
struct Feature {
  std::uint64_t id = 0;
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_px = Eigen::Vector2d::Zero();
};

/// The tracked features of one image, at the camera clock (stamp of mid-exposure).
struct FeatureFrame {
  Timestamp stamp = 0;
  int width = 0;
  int height = 0;
  std::vector<Feature> features;
};

}  // namespace vilog
