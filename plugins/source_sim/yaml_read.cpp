#include "yaml_read.h"

#include <cmath>
#include <cstdint>
#include <sstream>

#include "vilog/errors.h"

namespace vilog::sim {

template <class T>
T readOr(const YAML::Node& node, const std::string& key, const T& fallback, const std::string& path) {
  if (!node || !node.IsMap()) return fallback;
  const YAML::Node& cnode = node;
  const YAML::Node v = cnode[key];
  if (!v || v.IsNull()) return fallback;
  try {
    return v.as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError(path + "." + key, "a value of the right type");
  }
}

template double readOr<double>(const YAML::Node&, const std::string&, const double&, const std::string&);
template int readOr<int>(const YAML::Node&, const std::string&, const int&, const std::string&);
template bool readOr<bool>(const YAML::Node&, const std::string&, const bool&, const std::string&);
template std::string readOr<std::string>(const YAML::Node&, const std::string&, const std::string&,
                                         const std::string&);
template std::uint64_t readOr<std::uint64_t>(const YAML::Node&, const std::string&, const std::uint64_t&,
                                             const std::string&);
template std::vector<double> readOr<std::vector<double>>(const YAML::Node&, const std::string&,
                                                         const std::vector<double>&, const std::string&);

Intervals readIntervals(const YAML::Node& node, const std::string& key, const std::string& path) {
  Intervals out;
  if (!node || !node.IsMap()) return out;
  const YAML::Node& cnode = node;
  const YAML::Node list = cnode[key];
  if (!list || list.IsNull()) return out;
  if (!list.IsSequence()) throw ConfigError(path + "." + key, "a list of [t0_s, t1_s] intervals");
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string item = path + "." + key + "[" + std::to_string(i) + "]";
    std::vector<double> v;
    try {
      v = list[i].as<std::vector<double>>();
    } catch (const YAML::Exception&) {
      throw ConfigError(item, "[t0_s, t1_s]");
    }
    if (v.size() != 2 || !(v[0] <= v[1])) throw ConfigError(item, "[t0_s, t1_s] with t0_s <= t1_s");
    out.spans.emplace_back(v[0], v[1]);
  }
  return out;
}

void emitPose(YAML::Emitter& out, const Pose& pose) {
  out << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "p" << YAML::Value << YAML::Flow << YAML::BeginSeq << pose.p.x() << pose.p.y()
      << pose.p.z() << YAML::EndSeq;
  out << YAML::Key << "q" << YAML::Value << YAML::Flow << YAML::BeginSeq << pose.q.x() << pose.q.y()
      << pose.q.z() << pose.q.w() << YAML::EndSeq;
  out << YAML::EndMap;
}

YAML::Node child(const YAML::Node& node, const std::string& key) {
  if (!node || !node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& c = node;
  const YAML::Node v = c[key];
  return (v && !v.IsNull()) ? v : YAML::Node(YAML::NodeType::Undefined);
}

std::string numberText(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

}  // namespace vilog::sim
