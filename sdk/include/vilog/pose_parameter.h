#pragma once
#include <string>

#include <yaml-cpp/yaml.h>

#include "vilog/export.h"
#include "vilog/pose.h"

namespace vilog {

/// A pose given in a config as `{p: [x, y, z], q: [x, y, z, w]}` (q a unit quaternion, Eigen's
/// x, y, z, w order; either key may be left out: 0 and identity) or `{matrix: 4 × 4}` (4 rows of
/// 4 numbers, or 16 numbers row by row; the upper-left 3 × 3 a rotation to 1e-3, the last row
/// 0 0 0 1), as calibration files write T_b_s. Throws ConfigError naming `path` (and `.p`, `.q`,
/// `.matrix`) for anything else.
VILOG_API Pose readPoseParameter(const YAML::Node& node, const std::string& path);

}  // namespace vilog
