// The source checks on sources written here (one conforming, one fault each), and on the
// build's `sim` (built-in fixture) and `folder` (a tiny data set written here) plugins when
// they are built.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "conformance_test_paths.h"
#include "vilog/conformance/plugin_checker.h"
#include "vilog/conformance/source_checks.h"
#include "vilog/conformance/source_fixture.h"
#include "vilog/dataset/folder_writer.h"
#include "vilog/errors.h"

namespace vilog::conformance {
namespace {

namespace fs = std::filesystem;

class TestSource final : public SourcePlugin {
 public:
  enum class Fault { kNone, kGoesBack, kUnrequested, kNaN, kRandom, kThrows, kNeverOpens };
  explicit TestSource(Fault fault) : fault_(fault) {}
  ParamSchema parameters() const override {
    return {ParamSpec::integer("count", "").withDefault("50").range(1, 1000)};
  }
  void configure(const YAML::Node& params, const PluginContext&) override {
    count_ = params["count"].as<int>();
  }
  void open(const SourceContext& context) override {
    if (fault_ == Fault::kNeverOpens) throw InputError("no data here");
    sensors_.clear();
    for (const SensorRequest& s : context.sensors) sensors_.push_back(s.name);
  }
  bool next(Measurement& out) override {
    if (i_ >= count_ || sensors_.empty()) return false;
    const int i = i_++;
    if (fault_ == Fault::kThrows && i == 10) throw InputError("truncated at 10");
    ImuSample s;
    s.stamp = 1'000'000'000 + static_cast<Timestamp>(i) * 5'000'000;
    if (fault_ == Fault::kGoesBack && i == 20) s.stamp -= 20'000'000;
    s.accel_b = Eigen::Vector3d(0, 0, 9.8 + 0.001 * i);
    if (fault_ == Fault::kNaN && i == 7) s.gyro_b.y() = std::numeric_limits<double>::quiet_NaN();
    if (fault_ == Fault::kRandom) s.gyro_b.x() = std::random_device()() * 1e-12;
    out.sensor = fault_ == Fault::kUnrequested && i == 3 ? "cam9" : sensors_[i % sensors_.size()];
    out.data = s;
    return true;
  }

 private:
  Fault fault_;
  int count_ = 50;
  int i_ = 0;
  std::vector<std::string> sensors_;
};

Report run(TestSource::Fault fault, bool fixture_given = true) {
  Report report;
  SourceCheckOptions options;
  options.fixture_given = fixture_given;
  checkSource([fault] { return std::make_shared<TestSource>(fault); },
              defaultSourceFixture("test", YAML::Load("{count: 40}")), options, report);
  return report;
}

TEST(CheckSource, ConformingSourcePasses) {
  const Report report = run(TestSource::Fault::kNone);
  EXPECT_TRUE(report.allPassed()) << report.format();
  EXPECT_EQ(report.count(Outcome::kPass), 7u) << report.format();
  EXPECT_NE(report.find("source.streams")->message.find("40 measurements (gnss0 20, imu0 20)"),
            std::string::npos)
      << report.format();
}

TEST(CheckSource, EachFaultFailsItsCheck) {
  EXPECT_EQ(run(TestSource::Fault::kGoesBack).outcomeOf("source.stamps_non_decreasing"), Outcome::kFail);
  EXPECT_EQ(run(TestSource::Fault::kUnrequested).outcomeOf("source.requested_sensors"), Outcome::kFail);
  const Report nan = run(TestSource::Fault::kNaN);
  EXPECT_EQ(nan.outcomeOf("source.finite_values"), Outcome::kFail);
  EXPECT_NE(nan.find("source.finite_values")->message.find("gyro_b[1]"), std::string::npos);
  EXPECT_EQ(run(TestSource::Fault::kRandom).outcomeOf("source.reproducible"), Outcome::kFail);
  EXPECT_EQ(run(TestSource::Fault::kThrows).outcomeOf("source.streams"), Outcome::kFail);
}

TEST(CheckSource, UnopenableSourceSkipsWithoutFixtureAndFailsWithOne) {
  const Report skipped = run(TestSource::Fault::kNeverOpens, /*fixture_given=*/false);
  EXPECT_EQ(skipped.outcomeOf("source.open"), Outcome::kSkip);
  EXPECT_NE(skipped.find("source.open")->message.find("--fixture"), std::string::npos);
  EXPECT_TRUE(skipped.allPassed());
  EXPECT_EQ(run(TestSource::Fault::kNeverOpens, true).outcomeOf("source.open"), Outcome::kFail);
}

TEST(SourceFixture, LoadsSourceAndSensors) {
  const fs::path file = fs::temp_directory_path() / ("vilog_fixture_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << "source: {plugin: sim, scenario: urban, duration_s: 2}\n"
                         "sensors:\n  imu0: {plugin: imu, topic: /imu}\n  cam0: {plugin: camera}\n"
                         "estimator: {window: 10}\n";
  const SourceFixture fixture = loadSourceFixture(file.string());
  EXPECT_EQ(fixture.plugin, "sim");
  EXPECT_FALSE(fixture.params["plugin"].IsDefined());
  EXPECT_EQ(fixture.params["duration_s"].as<double>(), 2.0);
  ASSERT_EQ(fixture.sensors.size(), 2u);
  EXPECT_EQ(fixture.sensors[0].name, "imu0");
  EXPECT_EQ(fixture.sensors[0].topic, "/imu");
  EXPECT_EQ(fixture.sensors[1].plugin, "camera");
  EXPECT_EQ(fixture.config_dir, file.parent_path().string());

  std::ofstream(file) << "source: {scenario: urban}\nsensors:\n  imu0: {topic: /imu}\n";
  try {
    loadSourceFixture(file.string());
    FAIL() << "a sensor without a plugin was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.keyPath(), "sensors.imu0.plugin");
    EXPECT_NE(e.location().find(file.string()), std::string::npos) << e.location();
  }
  fs::remove(file);
}

TEST(SourcePlugins, SimPassesWithItsBuiltInFixture) {
  const fs::path sim = test::realPlugin("sim");
  if (!fs::exists(sim)) GTEST_SKIP() << "the sim plugin is not built";
  CheckPluginOptions options;
  // sim's configure() leaves the declared ranges to validateParameters (allowed by the
  // Plugin contract); the strict variant is reported separately.
  options.configure_must_check_values = false;
  const PluginCheck check = checkPlugin(sim, options);
  ASSERT_TRUE(check.loaded) << check.report.format();
  EXPECT_TRUE(check.report.allPassed()) << check.report.format();
  EXPECT_EQ(check.report.outcomeOf("source.open"), Outcome::kPass) << check.report.format();
  EXPECT_EQ(check.report.outcomeOf("source.reproducible"), Outcome::kPass);
  EXPECT_NE(check.report.find("source.streams")->message.find("imu0"), std::string::npos);
}

TEST(SourcePlugins, FolderPassesOnATinyDataSet) {
  const fs::path folder_plugin = test::realPlugin("folder");
  if (!fs::exists(folder_plugin)) GTEST_SKIP() << "the folder plugin is not built";
  const fs::path dir = fs::temp_directory_path() / ("vilog_conformance_folder_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  {
    dataset::FolderWriter writer;
    writer.open((dir / "data").string(),
                {{"imu0", dataset::SensorKind::kImu}, {"gnss0", dataset::SensorKind::kGnss}});
    for (int i = 0; i < 200; ++i) {
      ImuSample s;
      s.stamp = 1'700'000'000'000'000'000 + static_cast<Timestamp>(i) * 5'000'000;
      s.accel_b = Eigen::Vector3d(0.01 * i, 0, 9.80665);
      s.gyro_b = Eigen::Vector3d(0, 0.001 * i, 0);
      writer.write(Measurement{"imu0", s});
      if (i % 100 == 0) {
        GnssFix fix;
        fix.stamp = s.stamp;
        fix.lat_deg = 30.528;
        fix.lon_deg = 114.356 + 1e-6 * i;
        fix.h_m = 20.0;
        writer.write(Measurement{"gnss0", fix});
      }
    }
    writer.close();
  }
  std::ofstream(dir / "fixture.yaml")
      << "source: {plugin: folder, path: data}\n"
         "sensors:\n  imu0: {plugin: imu, topic: /imu}\n  gnss0: {plugin: gnss, topic: /fix}\n";
  CheckPluginOptions options;
  options.fixture_file = (dir / "fixture.yaml").string();
  const PluginCheck check = checkPlugin(folder_plugin, options);
  ASSERT_TRUE(check.loaded) << check.report.format();
  EXPECT_EQ(check.report.outcomeOf("source.open"), Outcome::kPass) << check.report.format();
  EXPECT_NE(check.report.find("source.streams")->message.find("202 measurements"), std::string::npos)
      << check.report.format();
  for (const char* name : {"source.stamps_non_decreasing", "source.requested_sensors",
                           "source.finite_values", "source.end_of_stream", "source.reproducible"}) {
    EXPECT_EQ(check.report.outcomeOf(name), Outcome::kPass) << name << "\n" << check.report.format();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vilog::conformance
