// ConfigDocument: locate() by the longest known prefix, withLocation(), configDir().
#include "config/config_document.h"

#include <gtest/gtest.h>

#include <string>

#include "config/key_path.h"

namespace vilog::kernel {
namespace {

ConfigDocument sampleDocument() {
  ConfigDocument document;
  document.main_file = "configs/run.yaml";
  document.origins[""] = {"configs/run.yaml", 1, false, ""};
  document.origins["sensors"] = {"configs/run.yaml", 4, false, ""};
  document.origins["sensors.imu0"] = {"configs/suite.yaml", 12, false, ""};
  document.origins["sensors.imu0.noise"] = {"configs/suite.yaml", 13, false, ""};
  document.origins["estimator.lm_iterations"] = {"configs/run.yaml", 2, false, ""};
  document.origins["estimator.lm_iterations[1]"] = {"configs/run.yaml", 3, false, ""};
  document.origins["source.seed"] = {"", 0, true, "--set source.seed=7"};
  return document;
}

TEST(ConfigDocumentTest, LocateUsesTheLongestKnownPrefix) {
  const ConfigDocument document = sampleDocument();
  EXPECT_EQ(document.locate("sensors.imu0.noise"), "configs/suite.yaml:13");
  EXPECT_EQ(document.locate("sensors.imu0.noise.gyro_sigma"), "configs/suite.yaml:13");
  EXPECT_EQ(document.locate("sensors.imu0.topic"), "configs/suite.yaml:12");
  EXPECT_EQ(document.locate("sensors.imu01"), "configs/run.yaml:4");  // not within sensors.imu0
  EXPECT_EQ(document.locate("estimator.lm_iterations[1]"), "configs/run.yaml:3");
  EXPECT_EQ(document.locate("estimator.lm_iterations[0]"), "configs/run.yaml:2");
  EXPECT_EQ(document.locate("source.seed"), "--set source.seed=7");
  EXPECT_EQ(document.locate("output.dir"), "configs/run.yaml:1");
  ConfigDocument bare;
  bare.main_file = "x.yaml";
  EXPECT_EQ(bare.locate("a.b"), "x.yaml");
}

TEST(ConfigDocumentTest, WithLocationFillsOnlyAnEmptyLocation) {
  const ConfigDocument document = sampleDocument();
  const ConfigError located = document.withLocation(
      ConfigError("sensors.imu0.noise.gyro_sigma", "expected a number > 0, got -1"));
  EXPECT_EQ(located.location(), "configs/suite.yaml:13");
  EXPECT_EQ(located.keyPath(), "sensors.imu0.noise.gyro_sigma");
  EXPECT_EQ(
      std::string(located.what()),
      "configs/suite.yaml:13: key 'sensors.imu0.noise.gyro_sigma': expected a number > 0, got -1");
  const ConfigError kept = document.withLocation(ConfigError("a", "b", "elsewhere.yaml:9"));
  EXPECT_EQ(kept.location(), "elsewhere.yaml:9");
}

TEST(ConfigDocumentTest, ConfigDir) {
  ConfigDocument document;
  document.main_file = "configs/topologies/lvi.yaml";
  EXPECT_EQ(document.configDir(), "configs/topologies");
  document.main_file = "lvi.yaml";
  EXPECT_EQ(document.configDir(), ".");
}

TEST(KeyPathTest, JoinParentAndWithin) {
  EXPECT_EQ(joinKeyPath("", "a"), "a");
  EXPECT_EQ(joinKeyPath("a", "b"), "a.b");
  EXPECT_EQ(itemKeyPath("a.b", 2), "a.b[2]");
  EXPECT_EQ(parentKeyPath("a.b.c"), "a.b");
  EXPECT_EQ(parentKeyPath("a.b[2]"), "a.b");
  EXPECT_EQ(parentKeyPath("a[0].b"), "a[0]");
  EXPECT_EQ(parentKeyPath("a"), "");
  EXPECT_EQ(parentKeyPath(""), "");
  EXPECT_TRUE(isWithinKeyPath("a.b.c", "a.b"));
  EXPECT_TRUE(isWithinKeyPath("a.b[0]", "a.b"));
  EXPECT_TRUE(isWithinKeyPath("a.b", "a.b"));
  EXPECT_FALSE(isWithinKeyPath("a.bc", "a.b"));
  EXPECT_FALSE(isWithinKeyPath("a", "a.b"));
  EXPECT_TRUE(isWithinKeyPath("x", ""));
}

}  // namespace
}  // namespace vilog::kernel
