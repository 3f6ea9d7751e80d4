// `--set KEY=VALUE`: nested keys, new keys, null, malformed texts, paths through non-maps, and
// the origin each override leaves.
#include "config/set_override.h"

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

class SetOverrideTest : public ConfigFilesTest {
 protected:
  std::string base() {
    return write("run.yaml",
                 "estimator:\n"                  // 1
                 "  window: 10\n"                // 2
                 "  keyframe:\n"                 // 3
                 "    min_interval_s: 0.05\n"    // 4
                 "sensors:\n"                    // 5
                 "  imu0: {plugin: imu}\n"       // 6
                 "  cam0: {plugin: camera}\n");  // 7
  }
};

TEST(ParseSetOverrideTest, SplitsAtTheFirstEqualsAndParsesTheValueAsYaml) {
  const SetOverride parsed = parseSetOverride("source.origin.h_m=a=b");
  EXPECT_EQ(parsed.keys, (std::vector<std::string>{"source", "origin", "h_m"}));
  EXPECT_EQ(parsed.value.Scalar(), "a=b");
  EXPECT_EQ(parsed.text, "--set source.origin.h_m=a=b");
  const SetOverride sequence = parseSetOverride("estimator.lm_iterations=[3, 5]");
  ASSERT_TRUE(sequence.value.IsSequence());
  EXPECT_EQ(sequence.value[1].as<int>(), 5);
  EXPECT_TRUE(parseSetOverride("sensors.cam0=").value.IsNull());
  EXPECT_TRUE(parseSetOverride("sensors.cam0=~").value.IsNull());
}

TEST(ParseSetOverrideTest, MalformedTextsAreConfigErrorsNamingThem) {
  for (const std::string bad :
       {"estimator.window", "=3", "a..b=1", ".a=1", "a.=1", "a b=1", "a[0]=1"}) {
    const ConfigError error = expectConfigError([&] { parseSetOverride(bad); });
    EXPECT_EQ(error.location(), "--set " + bad) << bad;
    EXPECT_THAT(error.expected(), HasSubstr("malformed override")) << bad;
  }
  const ConfigError yaml =
      expectConfigError([] { parseSetOverride("estimator.lm_iterations=[1,"); });
  EXPECT_EQ(yaml.keyPath(), "estimator.lm_iterations");
  EXPECT_EQ(yaml.location(), "--set estimator.lm_iterations=[1,");
  EXPECT_THAT(yaml.expected(), HasSubstr("not valid YAML"));
  EXPECT_EQ(std::string(yaml.what())
                .rfind("--set estimator.lm_iterations=[1,: key "
                       "'estimator.lm_iterations': the value '[1,' is not valid YAML",
                       0),
            0u)
      << yaml.what();
  EXPECT_THAT(expectConfigError([] { parseSetOverride("include=x.yaml"); }).expected(),
              HasSubstr("includes"));
}

TEST_F(SetOverrideTest, OverridesANestedKeyAndRecordsItsOrigin) {
  const ConfigDocument document = loadConfig(base(), {"estimator.keyframe.min_interval_s=0.1"});
  EXPECT_EQ(document.root["estimator"]["keyframe"]["min_interval_s"].Scalar(), "0.1");
  EXPECT_EQ(document.root["estimator"]["window"].as<int>(), 10);
  EXPECT_EQ(document.locate("estimator.keyframe.min_interval_s"),
            "--set estimator.keyframe.min_interval_s=0.1");
  EXPECT_TRUE(document.origins.at("estimator.keyframe.min_interval_s").from_set);
  // The parent keeps its file origin.
  EXPECT_EQ(document.locate("estimator.keyframe"), path("run.yaml") + ":3");
}

TEST_F(SetOverrideTest, CreatesNewKeysAndTheMapsOnTheWay) {
  const ConfigDocument document = loadConfig(
      base(), {"source.seed=7", "sensors.gnss0.origin.lat_deg=30.5", "output.dir=out/x"});
  EXPECT_EQ(document.root["source"]["seed"].as<int>(), 7);
  EXPECT_DOUBLE_EQ(document.root["sensors"]["gnss0"]["origin"]["lat_deg"].as<double>(), 30.5);
  EXPECT_EQ(document.root["output"]["dir"].as<std::string>(), "out/x");
  EXPECT_EQ(document.locate("sensors.gnss0"), "--set sensors.gnss0.origin.lat_deg=30.5");
  EXPECT_EQ(document.locate("sensors.gnss0.origin.lat_deg.below"),
            "--set sensors.gnss0.origin.lat_deg=30.5");
  EXPECT_EQ(document.locate("source"), "--set source.seed=7");
  // New keys go to the end; existing ones keep their place.
  std::vector<std::string> sensors;
  for (const auto& entry : document.root["sensors"]) sensors.push_back(entry.first.Scalar());
  EXPECT_EQ(sensors, (std::vector<std::string>{"imu0", "cam0", "gnss0"}));
}

TEST_F(SetOverrideTest, ReplacesAWholeSubtreeAndLaterOverridesWin) {
  const ConfigDocument document =
      loadConfig(base(), {"sensors.cam0={plugin: camera2, topic: /c}", "sensors.cam0.topic=/d"});
  EXPECT_EQ(document.root["sensors"]["cam0"]["plugin"].as<std::string>(), "camera2");
  EXPECT_EQ(document.root["sensors"]["cam0"]["topic"].as<std::string>(), "/d");
  EXPECT_EQ(document.locate("sensors.cam0.plugin"),
            "--set sensors.cam0={plugin: camera2, topic: /c}");
  EXPECT_EQ(document.locate("sensors.cam0.topic"), "--set sensors.cam0.topic=/d");
}

TEST_F(SetOverrideTest, NullRemovesAnExistingKey) {
  const ConfigDocument document = loadConfig(base(), {"sensors.cam0=null", "source.origin=~"});
  EXPECT_FALSE(hasChild(findChild(document.root, "sensors"), "cam0"));
  EXPECT_EQ(document.origins.count("sensors.cam0.plugin"), 0u);
  // Nothing to remove: set to null.
  EXPECT_TRUE(findChild(findChild(document.root, "source"), "origin").IsNull());
}

TEST_F(SetOverrideTest, APathThroughANonMapIsAnError) {
  const ConfigError error =
      expectConfigError([&] { loadConfig(base(), {"estimator.window.size=3"}); });
  EXPECT_EQ(error.keyPath(), "estimator.window.size");
  EXPECT_EQ(error.location(), "--set estimator.window.size=3");
  EXPECT_THAT(error.expected(), HasSubstr("'estimator.window' is '10', not a map"));
}

TEST_F(SetOverrideTest, MalformedOverrideThroughLoadConfig) {
  const ConfigError error = expectConfigError([&] { loadConfig(base(), {"estimator.window"}); });
  EXPECT_EQ(error.location(), "--set estimator.window");
  EXPECT_THAT(error.what(), HasSubstr("--set estimator.window: "));
}

TEST_F(SetOverrideTest, ApplyOnADocumentWithACustomOriginText) {
  ConfigDocument document = loadConfig(base(), {});
  SetOverride out_dir;
  out_dir.keys = {"output", "dir"};
  out_dir.value = YAML::Node("results: [1]");  // a string, not parsed as YAML
  out_dir.text = "--out results: [1]";
  applySetOverride(out_dir, document);
  EXPECT_EQ(document.root["output"]["dir"].as<std::string>(), "results: [1]");
  EXPECT_EQ(document.locate("output.dir"), "--out results: [1]");
}

}  // namespace
}  // namespace vilog::kernel
