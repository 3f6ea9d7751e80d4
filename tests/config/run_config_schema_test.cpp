// The run config's kernel schema and the plugin nodes, through loadConfig: defaults, each kind of
// error with its key path and its line (or --set), and the split of plugin parameters.
#include "config/run_config_schema.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>

#include "config/config_loader.h"
#include "config/yaml_access.h"
#include "config_test_util.h"

namespace vilog::kernel {
namespace {

using testing::ConfigFilesTest;
using testing::expectConfigError;
using ::testing::HasSubstr;

class RunConfigSchemaTest : public ConfigFilesTest {
 protected:
  // Loads `text` as run.yaml (with `sets`) and validates its kernel part.
  YAML::Node validate(const std::string& text, const std::vector<std::string>& sets = {}) {
    document_ = loadConfig(write("run.yaml", text), sets);
    return validateRunConfig(document_);
  }
  ConfigError validateError(const std::string& text, const std::vector<std::string>& sets = {}) {
    return expectConfigError([&] { validate(text, sets); });
  }
  std::string file() const { return path("run.yaml"); }

  ConfigDocument document_;
};

// What an IMU plugin might declare.
ParamSchema imuSchema() {
  return {ParamSpec::map("noise", "",
                         {ParamSpec::real("gyro_sigma", "").greaterThan(0).required(),
                          ParamSpec::real("accel_sigma", "").greaterThan(0).withDefault("0.02")}),
          ParamSpec::real("rate_hz", "").greaterThan(0).withDefault("200")};
}

TEST_F(RunConfigSchemaTest, FillsTheKernelDefaults) {
  const YAML::Node root = validate("sensors:\n  imu0: {plugin: imu}\n");
  EXPECT_EQ(root["plugin_paths"].size(), 0u);
  EXPECT_EQ(root["source"]["plugin"].as<std::string>(), "sim");
  EXPECT_EQ(root["policy"]["plugin"].as<std::string>(), "chi2");
  EXPECT_EQ(root["estimator"]["window"].as<int>(), 20);
  EXPECT_EQ(root["estimator"]["lm_iterations"][0].as<int>(), 4);
  EXPECT_EQ(root["estimator"]["lm_iterations"][1].as<int>(), 6);
  EXPECT_TRUE(root["estimator"]["marginalize"].as<bool>());
  EXPECT_EQ(root["estimator"]["threads"].as<int>(), 1);
  EXPECT_DOUBLE_EQ(root["estimator"]["keyframe"]["min_interval_s"].as<double>(), 0.05);
  EXPECT_DOUBLE_EQ(root["estimator"]["keyframe"]["max_interval_s"].as<double>(), 0.5);
  EXPECT_DOUBLE_EQ(root["estimator"]["keyframe"]["min_translation_m"].as<double>(), 0.5);
  EXPECT_DOUBLE_EQ(root["estimator"]["keyframe"]["min_rotation_deg"].as<double>(), 10.0);
  EXPECT_EQ(root["output"]["dir"].as<std::string>(), "out/run");
  EXPECT_EQ(root["sensors"]["imu0"]["plugin"].as<std::string>(), "imu");
  // The input document is not changed.
  EXPECT_FALSE(hasChild(document_.root, "estimator"));
}

TEST_F(RunConfigSchemaTest, WrongTypeNamesKeyPathAndLine) {
  const ConfigError error = validateError(
      "estimator:\n"       // 1
      "  threads: 2\n"     // 2
      "  window: abc\n");  // 3
  EXPECT_EQ(error.keyPath(), "estimator.window");
  EXPECT_EQ(error.location(), file() + ":3");
  EXPECT_EQ(std::string(error.what()),
            file() + ":3: key 'estimator.window': expected an integer in [2, 1000], got 'abc'");
}

TEST_F(RunConfigSchemaTest, UnknownKeyAtDepthThreeWithSuggestion) {
  const ConfigError error = validateError(
      "estimator:\n"                // 1
      "  keyframe:\n"               // 2
      "    max_interval_s: 1\n"     // 3
      "    min_intervl_s: 0.1\n");  // 4
  EXPECT_EQ(error.keyPath(), "estimator.keyframe.min_intervl_s");
  EXPECT_EQ(error.location(), file() + ":4");
  EXPECT_THAT(error.expected(), HasSubstr("did you mean 'min_interval_s'?"));
  const ConfigError top = validateError("ouput: {dir: x}\n");
  EXPECT_EQ(top.keyPath(), "ouput");
  EXPECT_EQ(top.location(), file() + ":1");
  EXPECT_THAT(top.expected(), HasSubstr("did you mean 'output'?"));
}

TEST_F(RunConfigSchemaTest, OutOfRangeAndVectorLength) {
  const ConfigError range = validateError("estimator:\n  keyframe:\n    max_interval_s: 0\n");
  EXPECT_EQ(range.keyPath(), "estimator.keyframe.max_interval_s");
  EXPECT_EQ(range.location(), file() + ":3");
  EXPECT_EQ(range.expected(), "expected a number in (0, 60], got 0");
  const ConfigError length = validateError("\nestimator: {lm_iterations: [1, 2, 3]}\n");
  EXPECT_EQ(length.keyPath(), "estimator.lm_iterations");
  EXPECT_EQ(length.location(), file() + ":2");
  EXPECT_THAT(length.expected(), HasSubstr("a sequence of 2 numbers"));
  const ConfigError fraction = validateError("estimator:\n  lm_iterations:\n    - 4\n    - 5.5\n");
  EXPECT_EQ(fraction.keyPath(), "estimator.lm_iterations[1]");
  EXPECT_EQ(fraction.location(), file() + ":4");
  EXPECT_EQ(fraction.expected(), "expected an integer in [0, 100], got 5.5");
  const ConfigError type = validateError("plugin_paths: {a: b}\n");
  EXPECT_EQ(type.keyPath(), "plugin_paths");
  EXPECT_EQ(type.expected(), "expected a sequence of strings, got a map");
}

TEST_F(RunConfigSchemaTest, KeyframeIntervalsMustBeOrdered) {
  const ConfigError error =
      validateError("estimator:\n  keyframe: {min_interval_s: 2, max_interval_s: 1}\n");
  EXPECT_EQ(error.keyPath(), "estimator.keyframe.min_interval_s");
  EXPECT_EQ(error.location(), file() + ":2");
  EXPECT_THAT(error.expected(), HasSubstr("at most estimator.keyframe.max_interval_s (1), got 2"));
}

TEST_F(RunConfigSchemaTest, MissingSensorPluginIsLocatedAtTheSensor) {
  const ConfigError error = validateError(
      "sensors:\n"               // 1
      "  imu0: {plugin: imu}\n"  // 2
      "  cam0:\n"                // 3
      "    topic: /cam0\n");     // 4
  EXPECT_EQ(error.keyPath(), "sensors.cam0.plugin");
  EXPECT_EQ(error.location(), file() + ":3");
  EXPECT_THAT(error.expected(), HasSubstr("missing required key"));
  const ConfigError not_map = validateError("sensors:\n  imu0: imu\n");
  EXPECT_EQ(not_map.keyPath(), "sensors.imu0");
  EXPECT_EQ(not_map.location(), file() + ":2");
  const ConfigError bad_topic = validateError("sensors:\n  imu0: {plugin: imu, topic: [a]}\n");
  EXPECT_EQ(bad_topic.keyPath(), "sensors.imu0.topic");
  const ConfigError bad_plugin = validateError("policy: {plugin: [chi2]}\n");
  EXPECT_EQ(bad_plugin.keyPath(), "policy.plugin");
}

TEST_F(RunConfigSchemaTest, ErrorFromASetIsLocatedAtTheSet) {
  const ConfigError error = validateError("estimator: {window: 10}\n", {"estimator.window=1"});
  EXPECT_EQ(
      std::string(error.what()),
      "--set estimator.window=1: key 'estimator.window': expected an integer in [2, 1000], got 1");
}

TEST_F(RunConfigSchemaTest, ErrorInAnIncludedFileIsLocatedThere) {
  write("suites/suite.yaml", "estimator:\n  marginalize: yes\n");
  const ConfigError error = validateError("include: suites/suite.yaml\noutput: {dir: o}\n");
  EXPECT_EQ(error.keyPath(), "estimator.marginalize");
  EXPECT_EQ(error.location(), path("suites/suite.yaml") + ":2");
  EXPECT_EQ(error.expected(), "expected true or false, got 'yes'");
}

TEST_F(RunConfigSchemaTest, PluginParametersAreValidatedWithTheirLine) {
  const YAML::Node root = validate(
      "source:\n"                 // 1
      "  scenario: urban\n"       // 2
      "  topic: kept\n"           // 3
      "sensors:\n"                // 4
      "  imu0:\n"                 // 5
      "    plugin: imu\n"         // 6
      "    topic: /imu\n"         // 7
      "    noise:\n"              // 8
      "      accel_sigma: 0.1\n"  // 9
      "      gyro_sigma: -1\n");  // 10
  const RunPluginNodes nodes = splitRunConfig(root);
  EXPECT_EQ(nodes.source.plugin, "sim");
  EXPECT_EQ(nodes.source.instance, "source");
  EXPECT_TRUE(nodes.source.topic.empty());
  EXPECT_EQ(nodes.source.params["topic"].as<std::string>(), "kept");  // not a kernel key here
  EXPECT_EQ(nodes.source.params["scenario"].as<std::string>(), "urban");
  EXPECT_FALSE(hasChild(nodes.source.params, "plugin"));
  EXPECT_EQ(nodes.policy.plugin, "chi2");
  EXPECT_EQ(nodes.policy.params.size(), 0u);
  ASSERT_EQ(nodes.sensors.size(), 1u);
  const PluginNode& imu = nodes.sensors[0];
  EXPECT_EQ(imu.plugin, "imu");
  EXPECT_EQ(imu.topic, "/imu");
  EXPECT_EQ(imu.path, "sensors.imu0");
  EXPECT_EQ(imu.instance, "imu0");
  EXPECT_FALSE(hasChild(imu.params, "plugin"));
  EXPECT_FALSE(hasChild(imu.params, "topic"));

  const ConfigError error =
      expectConfigError([&] { validatePluginParams(document_, imu, imuSchema()); });
  EXPECT_EQ(std::string(error.what()),
            file() + ":10: key 'sensors.imu0.noise.gyro_sigma': expected a number > 0, got -1");

  // A missing required plugin parameter is located at the map that lacks it.
  validate("sensors:\n  imu0:\n    plugin: imu\n    noise:\n      accel_sigma: 0.1\n");
  const PluginNode imu2 = splitRunConfig(validateRunConfig(document_)).sensors[0];
  const ConfigError missing =
      expectConfigError([&] { validatePluginParams(document_, imu2, imuSchema()); });
  EXPECT_EQ(missing.keyPath(), "sensors.imu0.noise.gyro_sigma");
  EXPECT_EQ(missing.location(), file() + ":4");
  // An unknown plugin parameter.
  validate("sensors:\n  imu0:\n    plugin: imu\n    rate_hx: 100\n");
  const PluginNode imu3 = splitRunConfig(validateRunConfig(document_)).sensors[0];
  const ConfigError unknown =
      expectConfigError([&] { validatePluginParams(document_, imu3, imuSchema()); });
  EXPECT_EQ(unknown.keyPath(), "sensors.imu0.rate_hx");
  EXPECT_EQ(unknown.location(), file() + ":4");
  EXPECT_THAT(unknown.expected(), HasSubstr("did you mean 'rate_hz'?"));
}

TEST_F(RunConfigSchemaTest, ValidPluginParamsAreFilledAndJoinedBack) {
  const YAML::Node root =
      validate("sensors:\n  imu0: {plugin: imu, topic: /imu, noise: {gyro_sigma: 0.001}}\n");
  const PluginNode imu = splitRunConfig(root).sensors[0];
  const YAML::Node params = validatePluginParams(document_, imu, imuSchema());
  EXPECT_DOUBLE_EQ(params["noise"]["accel_sigma"].as<double>(), 0.02);
  EXPECT_DOUBLE_EQ(params["rate_hz"].as<double>(), 200.0);
  const YAML::Node joined = joinPluginNode(imu, params);
  std::vector<std::string> keys;
  for (const auto& entry : joined) keys.push_back(entry.first.Scalar());
  EXPECT_EQ(keys, (std::vector<std::string>{"plugin", "topic", "noise", "rate_hz"}));
  EXPECT_EQ(joined["topic"].as<std::string>(), "/imu");
}

// stamp_shift_s is the kernel's (like plugin and topic): stripped from a sensor's parameters,
// bounded to 1 s, shown back in the effective node; on a source or a policy it is the plugin's.
TEST_F(RunConfigSchemaTest, StampShiftIsAKernelKeyOfASensor) {
  const YAML::Node root = validate(
      "sensors:\n  imu0: {plugin: imu, rate_hz: 200}\n"
      "  cam0: {plugin: camera, stamp_shift_s: -0.012}\n");
  const RunPluginNodes nodes = splitRunConfig(root);
  EXPECT_FALSE(nodes.sensors[0].stamp_shift_s.has_value());
  ASSERT_TRUE(nodes.sensors[1].stamp_shift_s.has_value());
  EXPECT_DOUBLE_EQ(*nodes.sensors[1].stamp_shift_s, -0.012);
  EXPECT_FALSE(hasChild(nodes.sensors[1].params, "stamp_shift_s"));
  const YAML::Node joined = joinPluginNode(nodes.sensors[1], nodes.sensors[1].params);
  EXPECT_EQ(joined["stamp_shift_s"].Scalar(), "-0.012");

  const ConfigError range =
      validateError("sensors:\n  cam0:\n    plugin: camera\n    stamp_shift_s: 1.5\n");
  EXPECT_EQ(range.keyPath(), "sensors.cam0.stamp_shift_s");
  EXPECT_EQ(range.location(), file() + ":4");
  EXPECT_EQ(range.expected(), "expected a number in [-1, 1], got 1.5");
  const ConfigError type =
      validateError("sensors:\n  cam0: {plugin: camera, stamp_shift_s: soon}\n");
  EXPECT_EQ(type.keyPath(), "sensors.cam0.stamp_shift_s");

  const PluginNode source =
      splitPluginNode(YAML::Load("{plugin: sim, stamp_shift_s: 0.1}"), "source", false);
  EXPECT_TRUE(hasChild(source.params, "stamp_shift_s"));
  EXPECT_FALSE(source.stamp_shift_s.has_value());
}

TEST_F(RunConfigSchemaTest, SplitPluginNodeRefusesANodeWithoutPlugin) {
  const ConfigError error =
      expectConfigError([] { splitPluginNode(YAML::Load("{topic: /x}"), "sensors.x", true); });
  EXPECT_EQ(error.keyPath(), "sensors.x.plugin");
  EXPECT_EQ(
      expectConfigError([] { splitPluginNode(YAML::Load("[1]"), "policy", false); }).keyPath(),
      "policy");
}

TEST_F(RunConfigSchemaTest, NullSensorFromASuiteIsGoneBeforeValidation) {
  write("suite.yaml", "sensors:\n  imu0: {plugin: imu}\n  cam0: {plugin: camera}\n");
  const YAML::Node root = validate("include: suite.yaml\nsensors: {cam0: null}\n");
  const RunPluginNodes nodes = splitRunConfig(root);
  ASSERT_EQ(nodes.sensors.size(), 1u);
  EXPECT_EQ(nodes.sensors[0].instance, "imu0");
}

TEST(RunConfigSchemaFormatTest, TheSchemaPrints) {
  const std::string table = formatParameters(runConfigSchema());
  EXPECT_THAT(table, HasSubstr("    min_rotation_deg"));
  EXPECT_THAT(table, HasSubstr("(0, 60]"));
}

}  // namespace
}  // namespace vilog::kernel
