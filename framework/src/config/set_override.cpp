#include "config/set_override.h"

#include <cctype>

#include "config/key_path.h"
#include "config/yaml_access.h"

namespace vilog::kernel {
namespace {

std::string trimmed(const std::string& text) {
  std::size_t first = 0;
  std::size_t last = text.size();
  while (first < last && std::isspace(static_cast<unsigned char>(text[first]))) ++first;
  while (last > first && std::isspace(static_cast<unsigned char>(text[last - 1]))) --last;
  return text.substr(first, last - first);
}

std::string joinedPath(const std::vector<std::string>& keys, std::size_t count) {
  std::string path;
  for (std::size_t i = 0; i < count; ++i) path = joinKeyPath(path, keys[i]);
  return path;
}

}  // namespace

SetOverride parseSetOverride(const std::string& text) {
  SetOverride result;
  result.text = "--set " + text;
  const std::string kShape =
      "malformed override: expected KEY=VALUE with a dotted KEY, e.g. "
      "--set source.seed=7";
  const std::size_t equals = text.find('=');
  if (equals == std::string::npos) throw ConfigError("", kShape, result.text);
  const std::string key = trimmed(text.substr(0, equals));
  if (key.empty()) throw ConfigError("", kShape, result.text);
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string segment = key.substr(start, dot == std::string::npos ? dot : dot - start);
    const bool bad_segment = segment.empty() || segment.find_first_of(" \t[]") != std::string::npos;
    if (bad_segment) {
      throw ConfigError(key, kShape + " (each segment of KEY a plain key name)", result.text);
    }
    result.keys.push_back(segment);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (result.keys.front() == "include") {
    throw ConfigError(key, "--set cannot change includes: they are merged before overrides",
                      result.text);
  }
  const std::string value_text = text.substr(equals + 1);
  try {
    result.value = YAML::Load(value_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(key, "the value '" + value_text + "' is not valid YAML: " + e.msg,
                      result.text);
  }
  return result;
}

void applySetOverride(const SetOverride& override, ConfigDocument& document) {
  const KeyOrigin origin{std::string(), 0, true, override.text};
  if (!document.root.IsMap()) document.root = YAML::Node(YAML::NodeType::Map);
  YAML::Node current;
  current.reset(document.root);  // rebinds the handle; plain assignment would rewrite the tree
  for (std::size_t i = 0; i + 1 < override.keys.size(); ++i) {
    const std::string& key = override.keys[i];
    const std::string path = joinedPath(override.keys, i + 1);
    const YAML::Node existing = findChild(current, key);
    if (!existing.IsDefined() || existing.IsNull()) {
      current[key] = YAML::Node(YAML::NodeType::Map);
      eraseOriginsWithin(document.origins, path);
      document.origins[path] = origin;
    } else if (!existing.IsMap()) {
      throw ConfigError(
          joinedPath(override.keys, override.keys.size()),
          "cannot set it: '" + path + "' is " + describeNode(existing) + ", not a map",
          override.text);
    }
    YAML::Node child = current[key];  // exists now: no insertion
    current.reset(child);
  }
  const std::string& last = override.keys.back();
  const std::string path = joinedPath(override.keys, override.keys.size());
  eraseOriginsWithin(document.origins, path);
  if (override.value.IsNull() && hasChild(current, last)) {
    current.remove(last);
    return;
  }
  current[last] = YAML::Clone(override.value);
  recordOrigins(override.value, path, origin, document.origins);
}

}  // namespace vilog::kernel
