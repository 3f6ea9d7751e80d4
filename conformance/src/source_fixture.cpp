#include "vilog/conformance/source_fixture.h"

#include "config/config_loader.h"
#include "vilog/errors.h"

namespace vilog::conformance {
namespace {

// The value of `key` in `map` by const iteration (non-const operator[] would insert it).
YAML::Node findChild(const YAML::Node& map, const std::string& key) {
  if (!map.IsDefined() || !map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  for (YAML::const_iterator it = map.begin(); it != map.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

}  // namespace

SourceFixture loadSourceFixture(const std::string& path) {
  const kernel::ConfigDocument document = kernel::loadConfig(path, {});
  auto error = [&document](const std::string& key_path, const std::string& expected) {
    return document.withLocation(ConfigError(key_path, expected));
  };
  SourceFixture fixture;
  fixture.config_dir = document.configDir();
  fixture.origin = "the fixture " + path;

  const YAML::Node source = findChild(document.root, "source");
  if (!source.IsDefined() || !source.IsMap()) {
    throw error("source", "a map: the source's parameters (and optionally `plugin`)");
  }
  fixture.params = YAML::Node(YAML::NodeType::Map);
  for (YAML::const_iterator it = source.begin(); it != source.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (key == "plugin") {
      if (!it->second.IsScalar()) throw error("source.plugin", "the name of a source plugin");
      fixture.plugin = it->second.Scalar();
      continue;
    }
    fixture.params[key] = YAML::Clone(it->second);
  }

  const YAML::Node sensors = findChild(document.root, "sensors");
  if (!sensors.IsDefined() || !sensors.IsMap()) {
    throw error("sensors", "a map of the sensors the source is opened with (name: {plugin, topic})");
  }
  for (YAML::const_iterator it = sensors.begin(); it != sensors.end(); ++it) {
    const std::string name = it->first.Scalar();
    const std::string key_path = "sensors." + name;
    const YAML::Node node = it->second;
    if (node.IsNull()) continue;  // removed by an including file
    if (!node.IsMap()) throw error(key_path, "a map {plugin, topic, ...}");
    const YAML::Node plugin = findChild(node, "plugin");
    if (!plugin.IsDefined() || !plugin.IsScalar()) {
      throw error(key_path + ".plugin", "the sensor's plugin name (imu, camera, lidar, gnss, ...)");
    }
    const YAML::Node topic = findChild(node, "topic");
    if (topic.IsDefined() && !topic.IsNull() && !topic.IsScalar()) {
      throw error(key_path + ".topic", "a topic name");
    }
    fixture.sensors.push_back(SensorRequest{
        name, plugin.Scalar(), topic.IsDefined() && topic.IsScalar() ? topic.Scalar() : "",
        YAML::Clone(node)});
  }
  return fixture;
}

SourceFixture defaultSourceFixture(const std::string& plugin_name,
                                   const YAML::Node& example_parameters) {
  SourceFixture fixture;
  fixture.plugin = plugin_name;
  fixture.origin = "the built-in fixture";
  if (plugin_name == "sim") {
    fixture.params = YAML::Load("{scenario: urban, duration_s: 5, seed: 1}");
  } else {
    fixture.params = example_parameters.IsDefined() && !example_parameters.IsNull()
                         ? YAML::Clone(example_parameters)
                         : YAML::Node(YAML::NodeType::Map);
  }
  fixture.sensors.push_back(
      SensorRequest{"imu0", "imu", "/imu", YAML::Load("{plugin: imu, topic: /imu}")});
  fixture.sensors.push_back(
      SensorRequest{"gnss0", "gnss", "/fix", YAML::Load("{plugin: gnss, topic: /fix}")});
  return fixture;
}

}  // namespace vilog::conformance
