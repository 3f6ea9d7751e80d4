// The `vilog` program as a user meets it: exit codes and messages (DESIGN.md: 0 success, 2 bad
// configuration or input, 3 not built yet), run as a separate process.
#include <array>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <sys/wait.h>

#include <gtest/gtest.h>

#include "pipeline_test_util.h"

namespace vilog::kernel {
namespace {

using testing::ScratchDir;

struct Result {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

Result runVilog(const std::string& args) {
  const std::string command = std::string(VILOG_EXECUTABLE) + " " + args + " 2>&1";
  Result result;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    result.output.append(buffer.data(), n);
  }
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

constexpr const char* kValid =
    "source: {plugin: sim, scenario: urban, duration_s: 3}\n"
    "policy: {plugin: chi2}\n"
    "sensors: {}\n";

TEST(VilogProgram, RunOnAnUnknownKeyExits2NamingTheKeyAndLine) {
  ScratchDir dir("cli_unknown_key");
  const std::string config =
      dir.write("bad.yaml", std::string(kValid) + "estimator:\n  widow: 10\n");
  const Result r = runVilog("run " + config);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("estimator.widow"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:5"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("window"), std::string::npos) << "no suggestion: " << r.output;
}

TEST(VilogProgram, RunOnAWrongTypeExits2NamingTheKey) {
  ScratchDir dir("cli_wrong_type");
  const std::string config =
      dir.write("bad.yaml", std::string(kValid) + "estimator: {window: twenty}\n");
  const Result r = runVilog("run " + config);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("estimator.window"), std::string::npos) << r.output;
}

TEST(VilogProgram, RunOnAnUnknownPluginExits2NamingThePlugin) {
  ScratchDir dir("cli_unknown_plugin");
  std::string text = kValid;
  text.replace(text.find("chi2"), 4, "chi_squared");
  const Result r = runVilog("run " + dir.write("bad.yaml", text));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("chi_squared"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("policy.plugin"), std::string::npos) << r.output;
}

TEST(VilogProgram, RunOnAMissingFileExits2NamingIt) {
  const Result r = runVilog("run /nonexistent/vilog.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/vilog.yaml"), std::string::npos) << r.output;
}

TEST(VilogProgram, RunWithoutAnImuSensorExits2NamingSensors) {
  ScratchDir dir("cli_no_imu");
  const Result r =
      runVilog("run " + dir.write("no_imu.yaml", kValid) + " --out " + (dir.path() / "o").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("'sensors'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("IMU"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "o")) << "nothing is written on a bad config";
}

TEST(VilogProgram, SimBagIsNotBuiltYetAndExits3) {
  ScratchDir dir("cli_bag");
  const std::string config = dir.write(
      "sim.yaml", "source: {plugin: sim, duration_s: 3}\nsensors:\n  imu0: {plugin: imu}\n");
  const Result r = runVilog("sim " + config + " --out " + (dir.path() / "d").string() +
                            " --bag " + (dir.path() / "x.bag").string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("not built yet"), std::string::npos) << r.output;
}

TEST(VilogProgram, SimWritesADataSetAndExits0) {
  ScratchDir dir("cli_sim");
  const std::string config = dir.write(
      "sim.yaml", "source: {plugin: sim, duration_s: 3}\nsensors:\n  imu0: {plugin: imu}\n");
  const std::string out = (dir.path() / "data").string();
  const Result r = runVilog("sim " + config + " --out " + out);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "data" / "dataset.yaml"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "data" / "imu0.csv"));
}

// `vilog sim` validates the whole config as `run` does: a typo in a sensor's node is caught by
// that sensor's plugin even though the simulator never reads the node.
TEST(VilogProgram, SimOnATypoUnderSensorsExits2NamingTheKey) {
  for (const auto& [node, key] : std::vector<std::pair<std::string, std::string>>{
           {"gnss0: {plugin: gnss, lever_armm: [0, 0, 0]}", "sensors.gnss0.lever_armm"},
           {"imu0: {plugin: imu, rate_hzz: 200}", "sensors.imu0.rate_hzz"}}) {
    ScratchDir dir("cli_sim_typo");
    const std::string config = dir.write(
        "sim.yaml", "source: {plugin: sim, duration_s: 3}\nsensors:\n  " + node + "\n");
    const Result r = runVilog("sim " + config + " --out " + (dir.path() / "d").string());
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(key), std::string::npos) << key << "\n" << r.output;
    EXPECT_NE(r.output.find("sim.yaml:3"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "d" / "dataset.yaml"));
  }
}

// A sensor whose estimator plugin is not built (the camera today) is still simulated; its node
// cannot be checked, and a warning says so.
// Every sensor node is validated against its plugin's schema before `vilog sim` writes anything
// (the camera's too, now that it is built): an unknown key exits 2 naming the file, line and key.
TEST(VilogProgram, SimValidatesTheCameraNodeAgainstItsPlugin) {
  ScratchDir dir("cli_sim_camera_node");
  const std::string config = dir.write(
      "sim.yaml",
      "source: {plugin: sim, duration_s: 2}\nsensors:\n  imu0: {plugin: imu}\n"
      "  cam0: {plugin: camera, whatever_the_camera_plugin_will_take: 1}\n");
  const Result r = runVilog("sim " + config + " --out " + (dir.path() / "d").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("sim.yaml:4"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sensors.cam0.whatever_the_camera_plugin_will_take"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "d" / "cam0.features.bin")) << r.output;
}

TEST(VilogProgram, BadCommandLineExits2) {
  const Result r = runVilog("run");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

TEST(VilogProgram, PluginsListsThePoliciesFromTheirOwnLibraries) {
  const Result r = runVilog("plugins");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const char* name : {"libvilog_plugin_chi2.so", "libvilog_plugin_keep_all.so",
                           "libvilog_plugin_schedule.so"}) {
    EXPECT_NE(r.output.find(name), std::string::npos) << name << "\n" << r.output;
  }
}

}  // namespace
}  // namespace vilog::kernel
