#pragma once
#include <string>

#include <yaml-cpp/yaml.h>

#include "vilog/errors.h"

namespace vilog {

/// Helpers for a plugin's configure(): reading its (already validated, see parameters.h) node.

/// `prefix.key`, or `key` when the prefix is empty: the key path a ConfigError names.
inline std::string joinParamKey(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

/// `params[key]` by const access (yaml-cpp 0.7's non-const operator[] inserts the key); an
/// undefined node when `params` is not a map.
inline YAML::Node paramChild(const YAML::Node& params, const std::string& key) {
  if (!params || !params.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& c = params;
  return c[key];
}

/// `params[key]` as T, `fallback` when absent or null; ConfigError naming `prefix.key` when it is
/// not a T.
template <class T>
T readParam(const YAML::Node& params, const std::string& key, T fallback, const std::string& prefix) {
  const YAML::Node node = paramChild(params, key);
  if (!node || node.IsNull()) return fallback;
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError(joinParamKey(prefix, key), "a value of the declared type");
  }
}

}  // namespace vilog
