#include "config/yaml_access.h"

namespace vilog::kernel {

YAML::Node findChild(const YAML::Node& map, const std::string& key) {
  if (map.IsMap()) {
    for (YAML::const_iterator it = map.begin(); it != map.end(); ++it) {
      if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
    }
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

bool hasChild(const YAML::Node& map, const std::string& key) {
  return findChild(map, key).IsDefined();
}

YAML::Node withoutChild(const YAML::Node& map, const std::string& key) {
  YAML::Node out(YAML::NodeType::Map);
  for (YAML::const_iterator it = map.begin(); it != map.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) continue;
    out.force_insert(YAML::Clone(it->first), YAML::Clone(it->second));
  }
  return out;
}

std::string describeNode(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "null";
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a sequence";
  return "'" + node.Scalar() + "'";
}

}  // namespace vilog::kernel
