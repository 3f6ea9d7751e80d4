// The effective config: written deterministically and read back equal, with quoted strings,
// nulls, doubles and key order preserved.
#include "config/config_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>
#include <string>

#include "config/config_loader.h"
#include "config/run_config_schema.h"
#include "config_test_util.h"

namespace vilog::kernel {
namespace {

using testing::ConfigFilesTest;

// Deep equality: same kinds, same scalar texts, same quoted-ness, same keys in the same order.
::testing::AssertionResult sameTree(const YAML::Node& a, const YAML::Node& b,
                                    const std::string& path) {
  if (a.Type() != b.Type()) return ::testing::AssertionFailure() << path << ": kinds differ";
  if (a.IsScalar()) {
    const bool a_quoted = a.Tag() == "!";
    const bool b_quoted = b.Tag() == "!";
    if (a.Scalar() != b.Scalar() || a_quoted != b_quoted) {
      return ::testing::AssertionFailure() << path << ": '" << a.Scalar() << "' (" << a.Tag()
                                           << ") vs '" << b.Scalar() << "' (" << b.Tag() << ")";
    }
  } else if (a.IsSequence() || a.IsMap()) {
    if (a.size() != b.size()) return ::testing::AssertionFailure() << path << ": sizes differ";
    if (a.IsSequence()) {
      for (std::size_t i = 0; i < a.size(); ++i) {
        auto r = sameTree(a[i], b[i], path + "[" + std::to_string(i) + "]");
        if (!r) return r;
      }
    } else {
      YAML::const_iterator ia = a.begin();
      YAML::const_iterator ib = b.begin();
      for (; ia != a.end(); ++ia, ++ib) {
        if (ia->first.Scalar() != ib->first.Scalar()) {
          return ::testing::AssertionFailure() << path << ": key '" << ia->first.Scalar()
                                               << "' vs '" << ib->first.Scalar() << "'";
        }
        auto r = sameTree(ia->second, ib->second, path + "." + ia->first.Scalar());
        if (!r) return r;
      }
    }
  }
  return ::testing::AssertionSuccess();
}

class ConfigWriterTest : public ConfigFilesTest {};

TEST_F(ConfigWriterTest, EffectiveConfigIsWrittenAndReadBackEqual) {
  write("suite.yaml",
        "sensors:\n"
        "  imu0: {plugin: imu, topic: /imu, noise: {gyro_sigma: 1.7e-4, accel_sigma: 0.1}}\n"
        "  cam0: {plugin: camera}\n");
  const std::string top =
      write("run.yaml",
            "include: suite.yaml\n"
            "source:\n"
            "  scenario: urban\n"
            "  seed: 1\n"
            "  label: '1.5'\n"
            "  nothing: 'null'\n"
            "  origin: ~\n"
            "  deep: {list: [{a: 1}, {b: [x, 'y, z']}], empty_map: {}, empty_list: []}\n"
            "  precise: 0.30000000000000004\n"
            "  text: \"a: b # c\"\n"
            "sensors:\n"
            "  cam0: null\n");
  const ConfigDocument document = loadConfig(top, {"estimator.window=30"});
  const YAML::Node effective = validateRunConfig(document);
  const std::string out = path("out/run1/config.yaml");
  writeEffectiveConfig(effective, out);

  const YAML::Node reread = YAML::LoadFile(out);
  EXPECT_TRUE(sameTree(effective, reread, ""));
  EXPECT_EQ(reread["estimator"]["window"].as<int>(), 30);
  EXPECT_EQ(reread["estimator"]["keyframe"]["min_rotation_deg"].as<double>(), 10.0);
  EXPECT_EQ(reread["source"]["label"].Tag(), "!");  // still a string
  EXPECT_EQ(reread["source"]["nothing"].Scalar(), "null");
  EXPECT_TRUE(reread["source"]["origin"].IsNull());
  EXPECT_EQ(reread["source"]["precise"].as<double>(), 0.30000000000000004);  // bit for bit
  EXPECT_FALSE(reread["sensors"]["cam0"].IsDefined());

  // The written file validates again to the same tree (a run can be repeated from it).
  const ConfigDocument again = loadConfig(out, {});
  EXPECT_TRUE(sameTree(validateRunConfig(again), effective, ""));
}

TEST_F(ConfigWriterTest, OutputIsDeterministicAndReadable) {
  const YAML::Node root =
      YAML::Load("b: {y: 1, x: [1, 2.5, -3e-05]}\na: [{k: v}]\nc: {}\nd: []\ne: ~\nf: 'quoted'\n");
  const std::string text = emitConfig(root);
  EXPECT_EQ(text,
            "b:\n"
            "  y: 1\n"
            "  x: [1, 2.5, -3e-05]\n"
            "a:\n"
            "  - k: v\n"
            "c: {}\n"
            "d: []\n"
            "e: ~\n"
            "f: \"quoted\"\n");
  EXPECT_EQ(emitConfig(YAML::Load(text)), text);
}

TEST_F(ConfigWriterTest, ProgramWrittenDoublesRoundTrip) {
  YAML::Node root(YAML::NodeType::Map);
  root["x"] = 0.1;
  root["y"] = 1.0 / 3.0;
  const YAML::Node reread = YAML::Load(emitConfig(root));
  EXPECT_EQ(reread["x"].as<double>(), 0.1);
  EXPECT_EQ(reread["y"].as<double>(), 1.0 / 3.0);
}

TEST_F(ConfigWriterTest, UnwritablePathIsAnInputError) {
  write("blocker", "a file, not a folder\n");
  EXPECT_THROW(writeEffectiveConfig(YAML::Load("a: 1"), path("blocker/config.yaml")),
               vilog::InputError);
}

}  // namespace
}  // namespace vilog::kernel
