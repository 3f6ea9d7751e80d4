#include "config/config_document.h"

#include <filesystem>

#include "config/key_path.h"

namespace vilog::kernel {

std::string formatKeyOrigin(const KeyOrigin& origin) {
  if (origin.from_set) return origin.set_text;
  if (origin.line <= 0) return origin.file;
  return origin.file + ":" + std::to_string(origin.line);
}

std::string ConfigDocument::locate(const std::string& key_path) const {
  std::string path = key_path;
  while (true) {
    const auto found = origins.find(path);
    if (found != origins.end()) return formatKeyOrigin(found->second);
    if (path.empty()) return main_file;
    path = parentKeyPath(path);
  }
}

ConfigError ConfigDocument::withLocation(const ConfigError& error) const {
  if (!error.location().empty()) return error;
  return ConfigError(error.keyPath(), error.expected(), locate(error.keyPath()));
}

std::string ConfigDocument::configDir() const {
  const std::filesystem::path parent = std::filesystem::path(main_file).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

}  // namespace vilog::kernel

namespace vilog::kernel {

void recordFileOrigins(const YAML::Node& node, const std::string& path, int line,
                       const std::string& file, KeyOrigins& origins) {
  origins[path] = KeyOrigin{file, line, false, std::string()};
  if (node.IsMap()) {
    for (YAML::const_iterator it = node.begin(); it != node.end(); ++it) {
      if (!it->first.IsScalar()) continue;
      recordFileOrigins(it->second, joinKeyPath(path, it->first.Scalar()),
                        it->first.Mark().line + 1, file, origins);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      recordFileOrigins(node[i], itemKeyPath(path, i), node[i].Mark().line + 1, file, origins);
    }
  }
}

void recordOrigins(const YAML::Node& node, const std::string& path, const KeyOrigin& origin,
                   KeyOrigins& origins) {
  origins[path] = origin;
  if (node.IsMap()) {
    for (YAML::const_iterator it = node.begin(); it != node.end(); ++it) {
      if (it->first.IsScalar()) {
        recordOrigins(it->second, joinKeyPath(path, it->first.Scalar()), origin, origins);
      }
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      recordOrigins(node[i], itemKeyPath(path, i), origin, origins);
    }
  }
}

void eraseOriginsWithin(KeyOrigins& origins, const std::string& prefix) {
  for (auto it = origins.lower_bound(prefix); it != origins.end();) {
    if (it->first.compare(0, prefix.size(), prefix) != 0) break;  // past every "prefix..." key
    if (isWithinKeyPath(it->first, prefix)) {
      it = origins.erase(it);
    } else {
      ++it;
    }
  }
}

void copyOriginsWithin(const KeyOrigins& from, const std::string& prefix, KeyOrigins& to) {
  for (auto it = from.lower_bound(prefix); it != from.end(); ++it) {
    if (it->first.compare(0, prefix.size(), prefix) != 0) break;
    if (isWithinKeyPath(it->first, prefix)) to[it->first] = it->second;
  }
}

}  // namespace vilog::kernel
