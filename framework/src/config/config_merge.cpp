#include "config/config_merge.h"

#include "config/key_path.h"
#include "config/yaml_access.h"

namespace vilog::kernel {
namespace {

YAML::Node mergeMaps(const YAML::Node& base, const YAML::Node& over, const std::string& path,
                     const KeyOrigins& base_origins, const KeyOrigins& over_origins,
                     KeyOrigins& origins) {
  YAML::Node out(YAML::NodeType::Map);
  for (YAML::const_iterator it = base.begin(); it != base.end(); ++it) {
    const std::string key = it->first.Scalar();
    const std::string key_path = joinKeyPath(path, key);
    const YAML::Node over_value = findChild(over, key);
    if (!over_value.IsDefined()) {
      out.force_insert(key, YAML::Clone(it->second));
      copyOriginsWithin(base_origins, key_path, origins);
    } else if (over_value.IsNull()) {
      continue;  // null over a base value: the key is removed
    } else if (over_value.IsMap() && it->second.IsMap()) {
      out.force_insert(
          key, mergeMaps(it->second, over_value, key_path, base_origins, over_origins, origins));
      const auto own = over_origins.find(key_path);
      if (own != over_origins.end()) origins[key_path] = own->second;
    } else {
      out.force_insert(key, YAML::Clone(over_value));
      copyOriginsWithin(over_origins, key_path, origins);
    }
  }
  for (YAML::const_iterator it = over.begin(); it != over.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (hasChild(base, key)) continue;
    out.force_insert(key, YAML::Clone(it->second));
    copyOriginsWithin(over_origins, joinKeyPath(path, key), origins);
  }
  return out;
}

}  // namespace

ConfigDocument mergeConfigDocuments(const ConfigDocument& base, const ConfigDocument& over) {
  ConfigDocument merged;
  merged.main_file = over.main_file;
  merged.root = mergeMaps(base.root, over.root, "", base.origins, over.origins, merged.origins);
  const auto root_origin = over.origins.find("");
  merged.origins[""] = root_origin != over.origins.end() ? root_origin->second
                                                         : KeyOrigin{over.main_file, 0, false, ""};
  return merged;
}

}  // namespace vilog::kernel
