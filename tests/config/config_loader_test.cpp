// loadConfig: parse errors, duplicate keys, includes (nesting, relative paths, lists, cycles,
// missing files), null removal and the origins of merged keys.
#include "config/config_loader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "config/yaml_access.h"
#include "config_test_util.h"

namespace vilog::kernel {
namespace {

using testing::ConfigFilesTest;
using testing::expectConfigError;
using ::testing::HasSubstr;

class ConfigLoaderTest : public ConfigFilesTest {};

std::vector<std::string> keysOf(const YAML::Node& map) {
  std::vector<std::string> keys;
  for (YAML::const_iterator it = map.begin(); it != map.end(); ++it)
    keys.push_back(it->first.Scalar());
  return keys;
}

TEST_F(ConfigLoaderTest, LoadsAFileAndRecordsTheLineOfEveryKey) {
  const std::string file = write("run.yaml",
                                 "# a comment\n"              // 1
                                 "estimator:\n"               // 2
                                 "  window: 10\n"             // 3
                                 "  lm_iterations: [1,\n"     // 4
                                 "    2]\n"                   // 5
                                 "sensors:\n"                 // 6
                                 "  imu0: {plugin: imu}\n");  // 7
  const ConfigDocument document = loadConfig(file, {});
  EXPECT_EQ(document.main_file, file);
  EXPECT_EQ(document.root["estimator"]["window"].as<int>(), 10);
  EXPECT_EQ(document.origins.at("estimator").line, 2);
  EXPECT_EQ(document.origins.at("estimator.window").line, 3);
  EXPECT_EQ(document.origins.at("estimator.lm_iterations[1]").line, 5);
  EXPECT_EQ(document.origins.at("sensors.imu0.plugin").line, 7);
  EXPECT_EQ(document.origins.at("sensors.imu0").file, file);
  EXPECT_FALSE(document.origins.at("sensors").from_set);
  EXPECT_EQ(document.locate("estimator.window"), file + ":3");
}

TEST_F(ConfigLoaderTest, EmptyFileIsAnEmptyMap) {
  const ConfigDocument document = loadConfig(write("empty.yaml", "# nothing\n"), {});
  ASSERT_TRUE(document.root.IsMap());
  EXPECT_EQ(document.root.size(), 0u);
}

TEST_F(ConfigLoaderTest, MissingFileIsAConfigError) {
  const std::string file = path("nope.yaml");
  const ConfigError error = expectConfigError([&] { loadConfig(file, {}); });
  EXPECT_EQ(error.location(), file);
  EXPECT_THAT(error.what(), HasSubstr("not found"));
}

TEST_F(ConfigLoaderTest, ParseErrorNamesFileAndLine) {
  const std::string file = write("bad.yaml",
                                 "estimator:\n"              // 1
                                 "  window: 10\n"            // 2
                                 "  lm_iterations: [1, 2\n"  // 3
                                 "policy: {}\n");            // 4 (the parser notices here)
  const ConfigError error = expectConfigError([&] { loadConfig(file, {}); });
  EXPECT_EQ(error.location(), file + ":4");
  EXPECT_THAT(error.expected(), HasSubstr("invalid YAML"));
  EXPECT_THAT(error.expected(), HasSubstr("end of sequence flow not found"));
  EXPECT_THAT(error.what(), HasSubstr(file + ":4: "));
}

TEST_F(ConfigLoaderTest, TopLevelMustBeOneMap) {
  const std::string list = write("list.yaml", "- a\n- b\n");
  EXPECT_THAT(expectConfigError([&] { loadConfig(list, {}); }).expected(),
              HasSubstr("expected a map at the top level, got a sequence"));
  const std::string two = write("two.yaml", "a: 1\n---\nb: 2\n");
  const ConfigError error = expectConfigError([&] { loadConfig(two, {}); });
  EXPECT_THAT(error.expected(), HasSubstr("one YAML document"));
  EXPECT_EQ(error.location(), two + ":3");
}

// Why the loader checks: yaml-cpp 0.7 accepts a duplicated key silently, keeps both entries when
// iterating, and a lookup finds the first.
TEST(YamlCppBehaviourTest, DuplicateKeysAreKeptSilently) {
  const YAML::Node node = YAML::Load("a: 1\nb: 2\na: 3\n");
  EXPECT_EQ(node.size(), 3u);
  EXPECT_EQ(node["a"].as<int>(), 1);
}

TEST_F(ConfigLoaderTest, DuplicateKeyAtDepthTwoNamesBothLines) {
  const std::string file = write("dup.yaml",
                                 "estimator:\n"          // 1
                                 "  window: 10\n"        // 2
                                 "  threads: 2\n"        // 3
                                 "  window: 30\n"        // 4
                                 "output: {dir: x}\n");  // 5
  const ConfigError error = expectConfigError([&] { loadConfig(file, {}); });
  EXPECT_EQ(error.keyPath(), "estimator.window");
  EXPECT_EQ(error.location(), file + ":4");
  EXPECT_EQ(error.expected(), "duplicated key: first at line 2, again at line 4");
  EXPECT_EQ(std::string(error.what()), file +
                                           ":4: key 'estimator.window': duplicated key: first at "
                                           "line 2, again at line 4");
}

TEST_F(ConfigLoaderTest, DuplicateKeyInsideASequenceAndInFlowStyle) {
  const std::string file = write("dup2.yaml",
                                 "source:\n"                     // 1
                                 "  items:\n"                    // 2
                                 "    - {a: 1, b: 2, a: 3}\n");  // 3
  const ConfigError error = expectConfigError([&] { loadConfig(file, {}); });
  EXPECT_EQ(error.keyPath(), "source.items[0].a");
  EXPECT_EQ(error.expected(), "duplicated key: first at line 3, again at line 3");
  const std::string top = write("dup3.yaml", "policy: {}\nsensors: {}\npolicy: {}\n");
  const ConfigError top_error = expectConfigError([&] { loadConfig(top, {}); });
  EXPECT_EQ(top_error.keyPath(), "policy");
  EXPECT_EQ(top_error.location(), top + ":3");
}

TEST_F(ConfigLoaderTest, NonScalarKeyIsRefused) {
  const std::string file = write("key.yaml", "sensors:\n  ? [a, b]\n  : 1\n");
  const ConfigError error = expectConfigError([&] { loadConfig(file, {}); });
  EXPECT_EQ(error.keyPath(), "sensors");
  EXPECT_THAT(error.expected(), HasSubstr("plain name"));
  EXPECT_EQ(error.location(), file + ":2");
}

// configs/topologies/lvi.yaml includes ../suites/suite.yaml, which includes base/common.yaml
// (relative to configs/suites/): two levels, relative paths from sub-folders.
TEST_F(ConfigLoaderTest, IncludesMergeRecursivelyAndTheIncludingFileWins) {
  write("configs/suites/base/common.yaml",
        "estimator:\n"                   // 1
        "  window: 10\n"                 // 2
        "  threads: 2\n"                 // 3
        "output: {dir: out/common}\n");  // 4
  write("configs/suites/suite.yaml",
        "include: base/common.yaml\n"           // 1
        "estimator:\n"                          // 2
        "  window: 15\n"                        // 3
        "sensors:\n"                            // 4
        "  imu0: {plugin: imu, topic: /imu}\n"  // 5
        "  cam0: {plugin: camera}\n");          // 6
  const std::string top = write("configs/topologies/lvi.yaml",
                                "include: ../suites/suite.yaml\n"  // 1
                                "estimator:\n"                     // 2
                                "  window: 20\n"                   // 3
                                "sensors:\n"                       // 4
                                "  imu0:\n"                        // 5
                                "    topic: /imu_raw\n");          // 6
  const ConfigDocument document = loadConfig(top, {});
  const YAML::Node& root = document.root;
  EXPECT_FALSE(hasChild(root, "include"));
  EXPECT_EQ(root["estimator"]["window"].as<int>(), 20);  // top wins
  EXPECT_EQ(root["estimator"]["threads"].as<int>(), 2);  // from two levels down
  EXPECT_EQ(root["output"]["dir"].as<std::string>(), "out/common");
  EXPECT_EQ(root["sensors"]["imu0"]["plugin"].as<std::string>(), "imu");  // merged per key
  EXPECT_EQ(root["sensors"]["imu0"]["topic"].as<std::string>(), "/imu_raw");
  EXPECT_EQ(root["sensors"]["cam0"]["plugin"].as<std::string>(), "camera");
  // Key order: the base's order, then new keys.
  EXPECT_EQ(keysOf(root), (std::vector<std::string>{"estimator", "output", "sensors"}));
  EXPECT_EQ(keysOf(root["estimator"]), (std::vector<std::string>{"window", "threads"}));

  // Every key knows which file and line it came from.
  const std::string common = path("configs/suites/base/common.yaml");
  const std::string suite = path("configs/suites/suite.yaml");
  EXPECT_EQ(document.locate("estimator.window"), top + ":3");
  EXPECT_EQ(document.locate("estimator.threads"), common + ":3");
  EXPECT_EQ(document.locate("output.dir"), common + ":4");
  EXPECT_EQ(document.locate("sensors.imu0.plugin"), suite + ":5");
  EXPECT_EQ(document.locate("sensors.imu0.topic"), top + ":6");
  EXPECT_EQ(document.locate("sensors.cam0.plugin"), suite + ":6");
  EXPECT_EQ(document.locate("sensors.cam0.missing.deeper"), suite + ":6");
  EXPECT_EQ(document.origins.count("include"), 0u);
}

TEST_F(ConfigLoaderTest, IncludeListMergesInOrder) {
  write("a.yaml", "estimator: {window: 5, threads: 3}\n");
  write("sub/b.yaml", "estimator: {window: 7}\npolicy: {plugin: keep_all}\n");
  const std::string top = write("top.yaml",
                                "include:\n"        // 1
                                "  - a.yaml\n"      // 2
                                "  - sub/b.yaml\n"  // 3
                                "policy: {confidence: 0.9}\n");
  const ConfigDocument document = loadConfig(top, {});
  EXPECT_EQ(document.root["estimator"]["window"].as<int>(), 7);  // later include wins
  EXPECT_EQ(document.root["estimator"]["threads"].as<int>(), 3);
  EXPECT_EQ(document.root["policy"]["plugin"].as<std::string>(), "keep_all");
  EXPECT_DOUBLE_EQ(document.root["policy"]["confidence"].as<double>(), 0.9);
  EXPECT_EQ(document.locate("estimator.window"), path("sub/b.yaml") + ":1");
}

TEST_F(ConfigLoaderTest, IncludeCycleNamesTheChain) {
  const std::string a = write("a.yaml", "include: sub/b.yaml\nestimator: {window: 5}\n");
  write("sub/b.yaml", "output: {dir: x}\ninclude: ../a.yaml\n");
  const ConfigError error = expectConfigError([&] { loadConfig(a, {}); });
  EXPECT_EQ(error.keyPath(), "include");
  EXPECT_EQ(error.location(), path("sub/b.yaml") + ":2");
  EXPECT_THAT(error.expected(),
              HasSubstr("include cycle: " + a + " -> " + path("sub/b.yaml") + " -> " + a));
  const std::string self = write("self.yaml", "include: self.yaml\n");
  EXPECT_THAT(expectConfigError([&] { loadConfig(self, {}); }).expected(),
              HasSubstr("include cycle: " + self + " -> " + self));
}

TEST_F(ConfigLoaderTest, DiamondIncludesAreNotACycle) {
  write("common.yaml", "estimator: {window: 9}\n");
  write("l.yaml", "include: common.yaml\n");
  write("r.yaml", "include: common.yaml\n");
  const std::string top = write("top.yaml", "include: [l.yaml, r.yaml]\n");
  EXPECT_EQ(loadConfig(top, {}).root["estimator"]["window"].as<int>(), 9);
}

TEST_F(ConfigLoaderTest, MissingIncludeNamesTheIncludingFileAndLine) {
  write("suites/base.yaml", "include: [other.yaml, gone.yaml]\n");
  write("suites/other.yaml", "{}\n");
  const std::string top = write("top.yaml", "# base\ninclude: suites/base.yaml\n");
  const ConfigError error = expectConfigError([&] { loadConfig(top, {}); });
  EXPECT_EQ(error.keyPath(), "include");
  EXPECT_EQ(error.location(), path("suites/base.yaml") + ":1");
  EXPECT_THAT(error.expected(), HasSubstr("'gone.yaml' not found"));
  EXPECT_THAT(error.expected(), HasSubstr(path("suites/gone.yaml")));

  const std::string direct = write("direct.yaml", "output: {}\n\ninclude: nothing.yaml\n");
  EXPECT_EQ(expectConfigError([&] { loadConfig(direct, {}); }).location(), direct + ":3");
}

TEST_F(ConfigLoaderTest, IncludeMustNameFiles) {
  const std::string file = write("inc.yaml", "include: {a: 1}\n");
  const ConfigError error = expectConfigError([&] { loadConfig(file, {}); });
  EXPECT_EQ(error.keyPath(), "include");
  EXPECT_THAT(error.expected(), HasSubstr("expected a file name or a sequence of file names"));
}

TEST_F(ConfigLoaderTest, ErrorsInsideAnIncludedFileNameThatFile) {
  write("base/suite.yaml", "sensors:\n  imu0: {plugin: imu}\n  imu0: {plugin: imu}\n");
  const std::string top = write("top.yaml", "include: base/suite.yaml\n");
  const ConfigError error = expectConfigError([&] { loadConfig(top, {}); });
  EXPECT_EQ(error.keyPath(), "sensors.imu0");
  EXPECT_EQ(error.location(), path("base/suite.yaml") + ":3");
}

TEST_F(ConfigLoaderTest, NullOverAnIncludedValueRemovesTheKeyAtEveryDepth) {
  write("suite.yaml",
        "sensors:\n"
        "  imu0: {plugin: imu}\n"
        "  cam0: {plugin: camera, topic: /cam0}\n"
        "  lidar0: {plugin: lidar}\n"
        "policy: {plugin: chi2, confidence: 0.95, frame_reject_ratio: 0.4}\n"
        "output: {dir: out/suite}\n");
  const std::string top = write("vi.yaml",
                                "include: suite.yaml\n"
                                "sensors:\n"
                                "  lidar0: null\n"  // removes a sensor
                                "  gnss0: ~\n"      // nothing to remove: kept as null
                                "policy:\n"
                                "  confidence: ~\n"  // depth 2: back to the plugin's default
                                "output:\n");        // a null map over a map: removed
  const ConfigDocument document = loadConfig(top, {});
  const YAML::Node sensors = findChild(document.root, "sensors");
  EXPECT_EQ(keysOf(sensors), (std::vector<std::string>{"imu0", "cam0", "gnss0"}));
  EXPECT_TRUE(findChild(sensors, "gnss0").IsNull());
  EXPECT_EQ(keysOf(findChild(document.root, "policy")),
            (std::vector<std::string>{"plugin", "frame_reject_ratio"}));
  EXPECT_FALSE(hasChild(document.root, "output"));
  EXPECT_EQ(document.origins.count("sensors.lidar0"), 0u);
  EXPECT_EQ(document.origins.count("sensors.lidar0.plugin"), 0u);
  EXPECT_EQ(document.origins.count("output.dir"), 0u);
  EXPECT_EQ(document.origins.count("sensors.cam0.topic"), 1u);
}

TEST_F(ConfigLoaderTest, NullWithoutAnIncludeIsKept) {
  const std::string file = write("plain.yaml", "source: {origin: ~}\n");
  EXPECT_TRUE(findChild(findChild(loadConfig(file, {}).root, "source"), "origin").IsNull());
}

TEST_F(ConfigLoaderTest, SequencesFromAnIncludeAreReplacedWhole) {
  write("base.yaml", "plugin_paths: [a, b, c]\n");
  const std::string top = write("top.yaml", "include: base.yaml\nplugin_paths: [z]\n");
  const ConfigDocument document = loadConfig(top, {});
  ASSERT_EQ(document.root["plugin_paths"].size(), 1u);
  EXPECT_EQ(document.root["plugin_paths"][0].as<std::string>(), "z");
  EXPECT_EQ(document.origins.count("plugin_paths[2]"), 0u);
}

}  // namespace
}  // namespace vilog::kernel
