#pragma once
#include <yaml-cpp/yaml.h>

#include <string>

namespace vilog::kernel {

/// The value of `key` in the map `map`, found by const iteration (an undefined node when absent
/// or when `map` is not a map). yaml-cpp 0.7's non-const operator[] inserts the key it looks for,
/// so config code looks keys up with this only.
YAML::Node findChild(const YAML::Node& map, const std::string& key);

/// True when `map` is a map holding `key`.
bool hasChild(const YAML::Node& map, const std::string& key);

/// A map with the entries of `map` except `key` (deep copies), in the same order.
YAML::Node withoutChild(const YAML::Node& map, const std::string& key);

/// "a map", "a sequence", "null", or the scalar in quotes: how a node is named in messages.
std::string describeNode(const YAML::Node& node);

}  // namespace vilog::kernel
