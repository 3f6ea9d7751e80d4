#pragma once
// A sequence of the simulator's rendered frames (source.camera.output: images) with the truth
// the simulator writes beside them (<camera>_image_truth.csv, docs/dataset_format.md), for the
// tracker's tests and benchmark: the frames come from the sim source itself (its object library,
// not a copy of the renderer), the truth is read back from the file, and the tracker gets the
// same intrinsics the frames were rendered with.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

// feature_tracker.h brings the plugin's camera_model.h (the sim has a file of that name too).
#include "feature_tracker.h"
#include "vilog/measurements/image.h"

namespace vilog::camera::testing {

/// A row of the truth file: what frame `stamp` shows of one landmark.
struct LandmarkTruth {
  std::uint32_t landmark = 0;
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();       // exact projection, distorted px
  double depth_m = 0.0;
  Eigen::Vector2d flow_px = Eigen::Vector2d::Zero();  // to the next frame's projection (NaN: none)
};

struct RenderedSequence {
  std::vector<Image> frames;                                  // in stamp order
  std::map<Timestamp, std::vector<LandmarkTruth>> truth;      // by frame stamp, read from the file
  CameraModel camera;                                         // the intrinsics rendered with
};

/// EuRoC cam0 (752 × 480, radtan) and the simulator's default camera, the i2Nav-Robot one
/// (1600 × 1200).
PinholeRadtan eurocCam0();
PinholeRadtan i2navCamera();

/// Renders cam0 of `sim_params` (a flow-style YAML map of the sim source's parameters without
/// `truth`; the camera's intrinsics are set from `K` under source.truth.cam0, and `cam0_extra`,
/// e.g. "rate_hz: 20", is added there), writes the truth file into a temporary directory and
/// reads it back; the first `frames` frames are rendered (the scenario is built for its
/// duration_s: mav lands 3 s before it, so a flight window needs a long scenario and a few of
/// its frames). Throws std::runtime_error naming the file and line on a malformed truth row.
RenderedSequence renderSequence(const std::string& sim_params, const PinholeRadtan& K,
                                std::size_t frames, const std::string& cam0_extra = "");

}  // namespace vilog::camera::testing
