// The sensor checks (sensor.*) on fixtures: the in-tree imu and gnss plugins pass on theirs;
// with non-zero true time offsets every check but the residual at the truth runs; the broken
// test sensors (the GNSS plugin behind a proxy with one fault each, reading a noise-free data
// set through the folder source) each fail the check of their fault.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "conformance_test_paths.h"
#include "vilog/conformance/plugin_checker.h"
#include "vilog/errors.h"

namespace vilog::conformance {
namespace {

namespace fs = std::filesystem;
using test::brokenPlugin;
using test::realPlugin;

fs::path configFile(const std::string& name) {
  return fs::path(VILOG_SOURCE_DIR) / "configs" / "conformance" / name;
}

const char* const kSensorChecks[] = {"sensor.fixture",
                                     "sensor.runs_clean",
                                     "sensor.factors.blocks",
                                     "sensor.factors.finite",
                                     "sensor.factors.outputs_written",
                                     "sensor.factors.residual_dim",
                                     "sensor.factors.same_residual",
                                     "sensor.factors.zero_residual",
                                     "sensor.factors.jacobians",
                                     "sensor.ready_until",
                                     "sensor.marginalised_blocks",
                                     "sensor.deterministic",
                                     "sensor.bad_input.nan",
                                     "sensor.bad_input.inf",
                                     "sensor.bad_input.out_of_order"};

void expectEverySensorCheckPasses(const PluginCheck& check) {
  ASSERT_TRUE(check.loaded) << check.report.format();
  for (const char* name : kSensorChecks) {
    EXPECT_EQ(check.report.outcomeOf(name), Outcome::kPass) << name << "\n"
                                                            << check.report.format();
  }
  EXPECT_TRUE(check.report.allPassed()) << check.report.format();
}

// The broken sensors read the gnss fixture's data, written once by `vilog sim`.
class BrokenSensors : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() /
                        ("vilog_sensor_checks_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    const std::string command =
        std::string(VILOG_EXECUTABLE) + " sim " + configFile("gnss.yaml").string() + " --out " +
        (*dir_ / "dataset").string() + " > " + (*dir_ / "sim.log").string() + " 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    // The gnss fixture's estimator and sensors, on the folder source: the simulator serves only
    // the in-tree plugin names, a data set serves its streams by sensor name.
    std::ofstream(*dir_ / "fixture.yaml") << "source: { plugin: folder, path: dataset }\n"
                                             "estimator: { window: 10 }\n"
                                             "policy: { plugin: keep_all }\n"
                                             "sensors:\n"
                                             "  imu0: { plugin: imu, topic: /imu, rate_hz: 200 }\n"
                                             "  gnss0:\n"
                                             "    plugin: conformance_sensor_good\n"
                                             "    topic: /fix\n"
                                             "    lever_arm: [0.0, -0.07, -0.365]\n"
                                             "    estimate_lever_arm: true\n"
                                             "output: { dir: out }\n";
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    dir_ = nullptr;
  }

  static PluginCheck check(const std::string& suffix) {
    CheckPluginOptions options;
    options.search_path = {brokenPlugin(suffix).parent_path()};
    options.fixture_file = *dir_ / "fixture.yaml";
    options.fixture_overrides = {"sensors.gnss0.plugin=conformance_sensor_" + suffix};
    return checkPlugin(brokenPlugin("sensor_" + suffix), options);
  }

  static fs::path* dir_;
};
fs::path* BrokenSensors::dir_ = nullptr;

TEST(SensorChecks, GnssPassesOnItsFixture) {
  CheckPluginOptions options;
  options.fixture_file = configFile("gnss.yaml");
  const PluginCheck check = checkPlugin(realPlugin("gnss"), options);
  expectEverySensorCheckPasses(check);
  // The checks are not vacuous: GNSS factors and the lever-arm prior, checked at the truth.
  const CheckResult* fixture = check.report.find("sensor.fixture");
  ASSERT_NE(fixture, nullptr);
  EXPECT_NE(fixture->message.find(" G"), std::string::npos) << fixture->message;
  EXPECT_NE(check.report.find("sensor.factors.zero_residual")->message.find("at the truth"),
            std::string::npos);
}

TEST(SensorChecks, ImuPassesOnItsFixture) {
  CheckPluginOptions options;
  options.fixture_file = configFile("imu.yaml");
  const PluginCheck check = checkPlugin(realPlugin("imu"), options);
  expectEverySensorCheckPasses(check);
  EXPECT_NE(check.report.find("sensor.fixture")->message.find(" I"), std::string::npos)
      << check.report.find("sensor.fixture")->message;
}

TEST(SensorChecks, NonZeroTimeOffsetsRunEveryCheckButTheResidualAtTheTruth) {
  CheckPluginOptions options;
  options.fixture_file = configFile("gnss_time_offset.yaml");
  const PluginCheck check = checkPlugin(realPlugin("gnss"), options);
  EXPECT_TRUE(check.report.allPassed()) << check.report.format();
  const CheckResult* zero = check.report.find("sensor.factors.zero_residual");
  ASSERT_NE(zero, nullptr);
  EXPECT_EQ(zero->outcome, Outcome::kSkip) << check.report.format();
  EXPECT_NE(zero->message.find("time offset"), std::string::npos) << zero->message;
  for (const char* name : kSensorChecks) {
    if (std::string(name) == "sensor.factors.zero_residual") continue;
    EXPECT_EQ(check.report.outcomeOf(name), Outcome::kPass) << name << "\n"
                                                            << check.report.format();
  }
}

TEST(SensorChecks, WithoutAFixtureTheFactorChecksAreSkipped) {
  const PluginCheck check = checkPlugin(realPlugin("gnss"));
  EXPECT_TRUE(check.report.allPassed()) << check.report.format();
  EXPECT_EQ(check.report.outcomeOf("sensor.fixture"), Outcome::kSkip);
}

TEST(SensorChecks, AFixtureWithoutThePluginFails) {
  CheckPluginOptions options;
  options.fixture_file = configFile("imu.yaml");
  const PluginCheck check = checkPlugin(realPlugin("gnss"), options);
  EXPECT_EQ(check.report.outcomeOf("sensor.fixture"), Outcome::kFail) << check.report.format();
  EXPECT_NE(check.report.find("sensor.fixture")->message.find("'gnss'"), std::string::npos);
}

TEST(SensorChecks, AFixtureTheKernelRefusesThrowsConfigError) {
  CheckPluginOptions options;
  options.fixture_file = configFile("gnss.yaml");
  options.fixture_overrides = {"estimator.no_such_key=1"};
  EXPECT_THROW(checkPlugin(realPlugin("gnss"), options), ConfigError);
}

TEST_F(BrokenSensors, TheCorrectTestSensorPasses) {
  // The same proxy without a fault, on the folder source: the truth comes from the data set.
  expectEverySensorCheckPasses(check("good"));
}

TEST_F(BrokenSensors, AFlippedJacobianSignFailsTheJacobianCheck) {
  const PluginCheck result = check("flipped_jacobian");
  EXPECT_EQ(result.report.outcomeOf("sensor.factors.jacobians"), Outcome::kFail)
      << result.report.format();
  EXPECT_NE(result.report.find("sensor.factors.jacobians")->message.find("modality 'G'"),
            std::string::npos);
  for (const char* name : {"sensor.factors.zero_residual", "sensor.factors.finite",
                           "sensor.factors.same_residual", "sensor.deterministic"}) {
    EXPECT_EQ(result.report.outcomeOf(name), Outcome::kPass) << name << "\n"
                                                             << result.report.format();
  }
}

TEST_F(BrokenSensors, ANanResidualFailsTheFiniteCheck) {
  const PluginCheck result = check("nan_residual");
  EXPECT_EQ(result.report.outcomeOf("sensor.factors.finite"), Outcome::kFail)
      << result.report.format();
  // Written (not left unwritten), in bounds, on live blocks.
  for (const char* name : {"sensor.factors.outputs_written", "sensor.factors.residual_dim",
                           "sensor.factors.blocks", "sensor.marginalised_blocks"}) {
    EXPECT_EQ(result.report.outcomeOf(name), Outcome::kPass) << name << "\n"
                                                             << result.report.format();
  }
}

TEST_F(BrokenSensors, ARandomResidualFailsTheTruthAndDeterminismChecks) {
  const PluginCheck result = check("random_residual");
  EXPECT_EQ(result.report.outcomeOf("sensor.factors.zero_residual"), Outcome::kFail)
      << result.report.format();
  EXPECT_EQ(result.report.outcomeOf("sensor.deterministic"), Outcome::kFail)
      << result.report.format();
  // A constant offset per factor: its Jacobians and its evaluations agree with themselves.
  for (const char* name :
       {"sensor.factors.jacobians", "sensor.factors.same_residual", "sensor.factors.finite"}) {
    EXPECT_EQ(result.report.outcomeOf(name), Outcome::kPass) << name << "\n"
                                                             << result.report.format();
  }
}

TEST_F(BrokenSensors, AFactorOnAMarginalisedBlockFails) {
  const PluginCheck result = check("marginalised_block");
  const CheckResult* marginalised = result.report.find("sensor.marginalised_blocks");
  ASSERT_NE(marginalised, nullptr);
  EXPECT_EQ(marginalised->outcome, Outcome::kFail) << result.report.format();
  EXPECT_NE(marginalised->message.find("left the window"), std::string::npos)
      << marginalised->message;
  // The kernel refuses that factor (its emit() throws): the run is not clean either.
  EXPECT_EQ(result.report.outcomeOf("sensor.runs_clean"), Outcome::kFail);
  EXPECT_EQ(result.report.outcomeOf("sensor.factors.jacobians"), Outcome::kPass)
      << result.report.format();
}

TEST_F(BrokenSensors, AnEmptyFixMeansNothingAndIsSkipped) {
  const PluginCheck result = check("good");
  const CheckResult* empty = result.report.find("sensor.bad_input.empty");
  ASSERT_NE(empty, nullptr) << result.report.format();
  EXPECT_EQ(empty->outcome, Outcome::kSkip) << result.report.format();
  // The other kinds were handed over, and the GNSS plugin dropped them with a warning.
  const CheckResult* nan = result.report.find("sensor.bad_input.nan");
  ASSERT_NE(nan, nullptr);
  EXPECT_NE(nan->message.find("dropped"), std::string::npos) << nan->message;
}

TEST_F(BrokenSensors, AReadyUntilGoingBackFails) {
  const PluginCheck result = check("ready_goes_back");
  const CheckResult* ready = result.report.find("sensor.ready_until");
  ASSERT_NE(ready, nullptr);
  EXPECT_EQ(ready->outcome, Outcome::kFail) << result.report.format();
  EXPECT_NE(ready->message.find("went back"), std::string::npos) << ready->message;
  for (const char* name : {"sensor.factors.jacobians", "sensor.factors.zero_residual",
                           "sensor.marginalised_blocks", "sensor.bad_input.nan"}) {
    EXPECT_EQ(result.report.outcomeOf(name), Outcome::kPass) << name << "\n"
                                                             << result.report.format();
  }
}

TEST_F(BrokenSensors, TrustingANanFixFailsTheBadInputChecks) {
  const PluginCheck result = check("trusts_input");
  for (const char* name : {"sensor.bad_input.nan", "sensor.bad_input.inf"}) {
    const CheckResult* bad = result.report.find(name);
    ASSERT_NE(bad, nullptr) << name;
    EXPECT_EQ(bad->outcome, Outcome::kFail) << result.report.format();
    EXPECT_NE(bad->message.find("finite"), std::string::npos) << bad->message;
  }
  // On the fixture's own (good) data it is a correct sensor.
  for (const char* name : {"sensor.factors.finite", "sensor.factors.zero_residual",
                           "sensor.deterministic", "sensor.bad_input.out_of_order"}) {
    EXPECT_EQ(result.report.outcomeOf(name), Outcome::kPass) << name << "\n"
                                                             << result.report.format();
  }
}

TEST_F(BrokenSensors, ThrowingSomethingElseThanInputErrorOnAnOldStampFails) {
  const PluginCheck result = check("throws_on_old_stamp");
  const CheckResult* bad = result.report.find("sensor.bad_input.out_of_order");
  ASSERT_NE(bad, nullptr);
  EXPECT_EQ(bad->outcome, Outcome::kFail) << result.report.format();
  EXPECT_NE(bad->message.find("not an InputError"), std::string::npos) << bad->message;
  for (const char* name : {"sensor.runs_clean", "sensor.bad_input.nan", "sensor.deterministic"}) {
    EXPECT_EQ(result.report.outcomeOf(name), Outcome::kPass) << name << "\n"
                                                             << result.report.format();
  }
}

}  // namespace
}  // namespace vilog::conformance
