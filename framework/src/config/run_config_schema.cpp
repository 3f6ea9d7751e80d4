#include "config/run_config_schema.h"

#include <cctype>

#include "config/key_path.h"
#include "config/yaml_access.h"
#include "vilog/errors.h"

namespace vilog::kernel {
namespace {

const char* const kDefaultSourcePlugin = "sim";
const char* const kDefaultPolicyPlugin = "chi2";

bool isPluginName(const YAML::Node& node) { return node.IsScalar() && !node.Scalar().empty(); }

ParamSchema stampShiftSchema() {
  return {ParamSpec::real("stamp_shift_s",
                          "added to every stamp of the sensor before its plugin sees it")
              .range(-kMaxStampShiftS, kMaxStampShiftS)
              .unit("s")};
}

// Checks a plugin node's kernel keys; returns a copy with `plugin` first (filled with
// `default_plugin` when absent and a default exists), then the other keys in the file's order.
YAML::Node checkPluginNode(const YAML::Node& node, const std::string& path,
                           const std::string& default_plugin, bool is_sensor) {
  const YAML::Node map =
      node.IsDefined() && !node.IsNull() ? node : YAML::Node(YAML::NodeType::Map);
  if (!map.IsMap()) {
    throw ConfigError(path, "expected a map with a 'plugin' key, got " + describeNode(map));
  }
  const std::string plugin_path = joinKeyPath(path, "plugin");
  const YAML::Node plugin = findChild(map, "plugin");
  YAML::Node out(YAML::NodeType::Map);
  if (!plugin.IsDefined()) {
    if (default_plugin.empty()) {
      throw ConfigError(plugin_path, "missing required key (expected a plugin name)");
    }
    out.force_insert("plugin", default_plugin);
  } else if (!isPluginName(plugin)) {
    throw ConfigError(plugin_path,
                      "expected a plugin name (a non-empty string), got " + describeNode(plugin));
  } else {
    out.force_insert("plugin", YAML::Clone(plugin));
  }
  if (is_sensor) {
    const YAML::Node topic = findChild(map, "topic");
    if (topic.IsDefined() && !topic.IsScalar()) {
      throw ConfigError(joinKeyPath(path, "topic"),
                        "expected a topic name (a string), got " + describeNode(topic));
    }
    const YAML::Node shift = findChild(map, "stamp_shift_s");
    if (shift.IsDefined()) {
      // The SDK's checks of a number (type, NaN, range), with their messages.
      YAML::Node probe(YAML::NodeType::Map);
      probe.force_insert("stamp_shift_s", YAML::Clone(shift));
      validateParameters(probe, stampShiftSchema(), path);
    }
  }
  for (YAML::const_iterator it = map.begin(); it != map.end(); ++it) {
    if (it->first.Scalar() == "plugin") continue;
    out.force_insert(YAML::Clone(it->first), YAML::Clone(it->second));
  }
  return out;
}

bool isIntegerText(const std::string& text) {
  std::size_t i = (!text.empty() && (text[0] == '+' || text[0] == '-')) ? 1 : 0;
  if (i == text.size()) return false;
  for (; i < text.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(text[i]))) return false;
  }
  return true;
}

void checkEstimator(const YAML::Node& estimator) {
  const YAML::Node iterations = findChild(estimator, "lm_iterations");
  for (std::size_t i = 0; i < iterations.size(); ++i) {
    if (!isIntegerText(iterations[i].Scalar())) {
      throw ConfigError(itemKeyPath("estimator.lm_iterations", i),
                        "expected an integer in [0, 100], got " + iterations[i].Scalar());
    }
  }
  const YAML::Node keyframe = findChild(estimator, "keyframe");
  const double min_interval = findChild(keyframe, "min_interval_s").as<double>();
  const double max_interval = findChild(keyframe, "max_interval_s").as<double>();
  if (min_interval > max_interval) {
    throw ConfigError("estimator.keyframe.min_interval_s",
                      "expected at most estimator.keyframe.max_interval_s (" +
                          findChild(keyframe, "max_interval_s").Scalar() + "), got " +
                          findChild(keyframe, "min_interval_s").Scalar());
  }
}

}  // namespace

ParamSchema runConfigSchema() {
  return {
      ParamSpec::stringList("plugin_paths",
                            "extra folders searched for plugins, before VILOG_PLUGIN_PATH")
          .withDefault("[]"),
      ParamSpec::any("source",
                     "the data source: `plugin` (default sim) and the source plugin's parameters")
          .withDefault("{}"),
      ParamSpec::map(
          "estimator", "the sliding-window estimator",
          {
              ParamSpec::integer("window", "keyframes in the sliding window")
                  .withDefault("20")
                  .range(2, 1000),
              ParamSpec::vector("lm_iterations", 2,
                                "Levenberg-Marquardt iterations before and after the policy "
                                "(N1, N2 of Algorithm 1; integers)")
                  .withDefault("[4, 6]")
                  .range(0, 100),
              ParamSpec::boolean("marginalize",
                                 "marginalise the leaving keyframe into a prior (false: drop it)")
                  .withDefault("true"),
              ParamSpec::integer("threads", "solver threads").withDefault("1").range(1, 64),
              ParamSpec::map(
                  "keyframe",
                  "when a keyframe is made: after min_interval_s, once the body moved "
                  "min_translation_m or turned min_rotation_deg; always after max_interval_s",
                  {
                      ParamSpec::real("min_interval_s", "least time between keyframes")
                          .withDefault("0.05")
                          .range(0, 10)
                          .unit("s"),
                      ParamSpec::real("max_interval_s", "most time between keyframes")
                          .withDefault("0.5")
                          .range(0, 60)
                          .greaterThan(0)
                          .unit("s"),
                      ParamSpec::real("min_translation_m", "motion that makes a keyframe")
                          .withDefault("0.5")
                          .range(0, 1000)
                          .unit("m"),
                      ParamSpec::real("min_rotation_deg", "rotation that makes a keyframe")
                          .withDefault("10")
                          .range(0, 180)
                          .unit("deg"),
                  }),
              ParamSpec::map(
                  "calibration",
                  "calibration observability (eq. 18): each window, the directions of a "
                  "sensor's calibration whose information (scaled by its prior's sigma) is "
                  "below hold_below are held in that window",
                  {
                      ParamSpec::real("hold_below",
                                      "scaled eigenvalue of the window's calibration "
                                      "information below which a direction is held (1: the "
                                      "data says less than the prior)")
                          .withDefault("1.0")
                          .range(0, 1e12),
                  }),
          }),
      ParamSpec::any("policy",
                     "the culling policy: `plugin` (default chi2) and the policy's parameters")
          .withDefault("{}"),
      ParamSpec::dict("sensors",
                      "sensor name -> `plugin` (required), `topic` (optional) and the sensor "
                      "plugin's parameters; `NAME: null` over an included suite removes it",
                      ParamSpec::any("<sensor>", "one sensor"))
          .withDefault("{}"),
      ParamSpec::map("output", "where the run writes its files",
                     {
                         ParamSpec::string("dir", "output folder (--out DIR overrides it)")
                             .withDefault("out/run"),
                     }),
  };
}

YAML::Node validateRunConfig(const ConfigDocument& document) {
  try {
    YAML::Node validated = validateParameters(document.root, runConfigSchema(), "");
    YAML::Node out(YAML::NodeType::Map);
    for (YAML::const_iterator it = validated.begin(); it != validated.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (key == "source") {
        out.force_insert(key, checkPluginNode(it->second, key, kDefaultSourcePlugin, false));
      } else if (key == "policy") {
        out.force_insert(key, checkPluginNode(it->second, key, kDefaultPolicyPlugin, false));
      } else if (key == "sensors") {
        YAML::Node sensors(YAML::NodeType::Map);
        for (YAML::const_iterator s = it->second.begin(); s != it->second.end(); ++s) {
          const std::string name = s->first.Scalar();
          sensors.force_insert(name, checkPluginNode(s->second, joinKeyPath(key, name), "", true));
        }
        out.force_insert(key, sensors);
      } else {
        if (key == "estimator") checkEstimator(it->second);
        out.force_insert(key, it->second);
      }
    }
    return out;
  } catch (const ConfigError& error) {
    throw document.withLocation(error);
  }
}

PluginNode splitPluginNode(const YAML::Node& node, const std::string& path, bool is_sensor) {
  if (!node.IsMap()) {
    throw ConfigError(path, "expected a map with a 'plugin' key, got " + describeNode(node));
  }
  PluginNode result;
  result.path = path;
  const std::size_t dot = path.rfind('.');
  result.instance = dot == std::string::npos ? path : path.substr(dot + 1);
  result.params = YAML::Node(YAML::NodeType::Map);
  const YAML::Node plugin = findChild(node, "plugin");
  if (!plugin.IsDefined()) {
    throw ConfigError(joinKeyPath(path, "plugin"), "missing required key (expected a plugin name)");
  }
  if (!isPluginName(plugin)) {
    throw ConfigError(joinKeyPath(path, "plugin"),
                      "expected a plugin name (a non-empty string), got " + describeNode(plugin));
  }
  result.plugin = plugin.Scalar();
  for (YAML::const_iterator it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (key == "plugin") continue;
    if (is_sensor && key == "topic") {
      if (!it->second.IsScalar()) {
        throw ConfigError(joinKeyPath(path, "topic"),
                          "expected a topic name (a string), got " + describeNode(it->second));
      }
      result.topic = it->second.Scalar();
      continue;
    }
    if (is_sensor && key == "stamp_shift_s") {
      try {
        result.stamp_shift_s = it->second.as<double>();
      } catch (const YAML::Exception&) {
        throw ConfigError(joinKeyPath(path, "stamp_shift_s"),
                          "expected a number of seconds, got " + describeNode(it->second));
      }
      continue;
    }
    result.params.force_insert(key, YAML::Clone(it->second));
  }
  return result;
}

RunPluginNodes splitRunConfig(const YAML::Node& validated_root) {
  RunPluginNodes nodes;
  nodes.source = splitPluginNode(findChild(validated_root, "source"), "source", false);
  nodes.policy = splitPluginNode(findChild(validated_root, "policy"), "policy", false);
  const YAML::Node sensors = findChild(validated_root, "sensors");
  if (sensors.IsMap()) {
    for (YAML::const_iterator it = sensors.begin(); it != sensors.end(); ++it) {
      nodes.sensors.push_back(
          splitPluginNode(it->second, joinKeyPath("sensors", it->first.Scalar()), true));
    }
  }
  return nodes;
}

YAML::Node validatePluginParams(const ConfigDocument& document, const PluginNode& node,
                                const ParamSchema& schema) {
  try {
    return validateParameters(node.params, schema, node.path);
  } catch (const ConfigError& error) {
    throw document.withLocation(error);
  }
}

YAML::Node joinPluginNode(const PluginNode& node, const YAML::Node& validated_params) {
  YAML::Node out(YAML::NodeType::Map);
  out.force_insert("plugin", node.plugin);
  if (!node.topic.empty()) out.force_insert("topic", node.topic);
  if (node.stamp_shift_s) {
    out.force_insert("stamp_shift_s", YAML::Load(formatParamNumber(*node.stamp_shift_s)));
  }
  if (validated_params.IsMap()) {
    for (YAML::const_iterator it = validated_params.begin(); it != validated_params.end(); ++it) {
      out.force_insert(YAML::Clone(it->first), YAML::Clone(it->second));
    }
  }
  return out;
}

}  // namespace vilog::kernel
