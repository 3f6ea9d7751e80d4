// The whole configuration is validated before any data is read: kernel keys, the plugins the
// config names, and each plugin's own parameters, every error located at file:line and key path.
#include "pipeline/run_assembly.h"

#include <gtest/gtest.h>

#include "pipeline_test_util.h"
#include "vilog/errors.h"

namespace vilog::kernel {
namespace {

using testing::ScratchDir;

// A config with one IMU sensor (the one modality every run needs).
constexpr const char* kBase =
    "source:\n"                        // line 1
    "  plugin: sim\n"                  // line 2
    "  scenario: urban\n"              // line 3
    "  duration_s: 4\n"                // line 4
    "policy:\n"                        // line 5
    "  plugin: chi2\n"                 // line 6
    "  confidence: 0.99\n"             // line 7
    "sensors:\n"                       // line 8
    "  imu0: {plugin: imu}\n"          // line 9
    "output: {dir: out/x}\n";          // line 10

std::string messageOf(const std::string& config, const std::vector<std::string>& sets = {}) {
  try {
    assembleRun(config, sets, "", AssemblyScope::kEverything);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RunAssembly, ValidConfigIsConfiguredWithEveryDefaultFilledIn) {
  ScratchDir dir("assembly_ok");
  const std::string config = dir.write("run.yaml", kBase);
  RunAssembly run = assembleRun(config, {}, "", AssemblyScope::kEverything);
  ASSERT_TRUE(run.source);
  ASSERT_TRUE(run.policy);
  ASSERT_EQ(run.sensors.size(), 1u);
  EXPECT_EQ(run.sensors[0].node.instance, "imu0");
  // The plugins' own defaults are in the effective config.
  EXPECT_DOUBLE_EQ(run.effective["policy"]["frame_reject_ratio"].as<double>(), 0.5);
  EXPECT_EQ(run.effective["estimator"]["window"].as<int>(), 20);
  EXPECT_TRUE(run.effective["source"]["seed"].IsDefined());
  EXPECT_EQ(run.output_dir, "out/x");
}

TEST(RunAssembly, OutOverridesOutputDir) {
  ScratchDir dir("assembly_out");
  const std::string config = dir.write("run.yaml", kBase);
  RunAssembly run = assembleRun(config, {}, "elsewhere", AssemblyScope::kEverything);
  EXPECT_EQ(run.output_dir, "elsewhere");
}

TEST(RunAssembly, UnknownPluginNamesTheKeyAndLine) {
  ScratchDir dir("assembly_unknown_plugin");
  std::string text = kBase;
  text.replace(text.find("plugin: chi2"), 12, "plugin: chi3");
  const std::string message = messageOf(dir.write("run.yaml", text));
  EXPECT_NE(message.find("run.yaml:6"), std::string::npos) << message;
  EXPECT_NE(message.find("policy.plugin"), std::string::npos) << message;
  EXPECT_NE(message.find("chi3"), std::string::npos) << message;
}

TEST(RunAssembly, PluginParameterOutOfRangeNamesTheKeyAndLine) {
  ScratchDir dir("assembly_range");
  std::string text = kBase;
  text.replace(text.find("confidence: 0.99"), 16, "confidence: 1.5");
  const std::string message = messageOf(dir.write("run.yaml", text));
  EXPECT_NE(message.find("run.yaml:7"), std::string::npos) << message;
  EXPECT_NE(message.find("policy.confidence"), std::string::npos) << message;
}

TEST(RunAssembly, UnknownPluginParameterNamesTheKeyAndLine) {
  ScratchDir dir("assembly_unknown_key");
  std::string text = kBase;
  text.replace(text.find("  duration_s: 4\n"), 16, "  duration_s: 4\n  sped_scale: 2\n");
  const std::string message = messageOf(dir.write("run.yaml", text));
  EXPECT_NE(message.find("run.yaml:5"), std::string::npos) << message;
  EXPECT_NE(message.find("source.sped_scale"), std::string::npos) << message;
}

TEST(RunAssembly, WrongTypeFromSetSaysSo) {
  ScratchDir dir("assembly_set");
  const std::string message =
      messageOf(dir.write("run.yaml", kBase), {"source.duration_s=long"});
  EXPECT_NE(message.find("--set source.duration_s=long"), std::string::npos) << message;
  EXPECT_NE(message.find("source.duration_s"), std::string::npos) << message;
}

TEST(RunAssembly, UnknownSensorPluginNamesTheSensor) {
  ScratchDir dir("assembly_sensor");
  std::string text = kBase;
  text.replace(text.find("imu0: {plugin: imu}"), 19, "imu9: {plugin: no_such_imu}");
  const std::string message = messageOf(dir.write("run.yaml", text));
  EXPECT_NE(message.find("sensors.imu9.plugin"), std::string::npos) << message;
  EXPECT_NE(message.find("run.yaml:9"), std::string::npos) << message;
}

TEST(RunAssembly, SourceOnlyScopeDoesNotNeedSensorPlugins) {
  ScratchDir dir("assembly_source_only");
  std::string text = kBase;
  text.replace(text.find("plugin: imu}"), 12, "plugin: not_built_imu}");
  RunAssembly run =
      assembleRun(dir.write("run.yaml", text), {}, "", AssemblyScope::kSourceOnly);
  ASSERT_EQ(run.source_context.sensors.size(), 1u);
  EXPECT_EQ(run.source_context.sensors[0].name, "imu0");
  EXPECT_EQ(run.source_context.sensors[0].plugin, "not_built_imu");
  EXPECT_FALSE(run.sensors[0].plugin);
}

TEST(RunAssembly, ARunWithoutAnImuSensorIsAConfigError) {
  ScratchDir dir("assembly_no_imu");
  std::string text = kBase;
  text.replace(text.find("sensors:\n  imu0: {plugin: imu}\n"), 30, "sensors: {}\n");
  const std::string message = messageOf(dir.write("run.yaml", text));
  EXPECT_NE(message.find("key 'sensors'"), std::string::npos) << message;
  EXPECT_NE(message.find("found 0"), std::string::npos) << message;
}

}  // namespace
}  // namespace vilog::kernel
