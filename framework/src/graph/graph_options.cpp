#include "graph/graph_options.h"

#include <cmath>

#include "config/yaml_access.h"

namespace vilog::kernel {

GraphOptions graphOptionsFromConfig(const YAML::Node& estimator) {
  GraphOptions options;
  if (const YAML::Node n = findChild(estimator, "window")) options.window = n.as<int>();
  if (const YAML::Node n = findChild(estimator, "lm_iterations"); n && n.IsSequence() &&
                                                                   n.size() == 2) {
    options.lm_iterations_first = static_cast<int>(std::lround(n[0].as<double>()));
    options.lm_iterations_second = static_cast<int>(std::lround(n[1].as<double>()));
  }
  if (const YAML::Node n = findChild(estimator, "marginalize")) options.marginalize = n.as<bool>();
  if (const YAML::Node n = findChild(estimator, "threads")) options.threads = n.as<int>();
  const YAML::Node keyframe = findChild(estimator, "keyframe");
  if (const YAML::Node n = findChild(keyframe, "min_interval_s")) {
    options.keyframe.min_interval = fromSeconds(n.as<double>());
  }
  if (const YAML::Node n = findChild(keyframe, "max_interval_s")) {
    options.keyframe.max_interval = fromSeconds(n.as<double>());
  }
  if (const YAML::Node n = findChild(keyframe, "min_translation_m")) {
    options.keyframe.min_translation_m = n.as<double>();
  }
  if (const YAML::Node n = findChild(keyframe, "min_rotation_deg")) {
    options.keyframe.min_rotation_rad = n.as<double>() * M_PI / 180.0;
  }
  const YAML::Node calibration = findChild(estimator, "calibration");
  if (const YAML::Node n = findChild(calibration, "hold_below")) {
    options.calibration_hold_below = n.as<double>();
  }
  return options;
}

}  // namespace vilog::kernel
