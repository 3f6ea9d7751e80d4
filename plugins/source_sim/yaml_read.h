#pragma once
#include <string>

#include <yaml-cpp/yaml.h>

#include "intervals.h"
#include "vilog/pose.h"

namespace vilog::sim {

/// Reads `node[key]` as T, or `fallback` when the key is absent or null. Uses only const
/// access (yaml-cpp 0.7's non-const operator[] inserts keys). Throws ConfigError naming
/// `path.key` when the value has the wrong type.
template <class T>
T readOr(const YAML::Node& node, const std::string& key, const T& fallback, const std::string& path);

/// Interval lists `[[t0, t1], ...]` (seconds since the scenario start, t0 ≤ t1).
Intervals readIntervals(const YAML::Node& node, const std::string& key, const std::string& path);

/// `node[key]` by const access, or an undefined node when node is not a map or the key is
/// absent or null.
YAML::Node child(const YAML::Node& node, const std::string& key);

/// A number as YAML text that reads back to the same double (17 significant digits): the
/// parameter schema's defaults.
std::string numberText(double v);

/// Writes a pose as `{p: [...], q: [x, y, z, w]}` into an emitter.
void emitPose(YAML::Emitter& out, const Pose& pose);

}  // namespace vilog::sim
