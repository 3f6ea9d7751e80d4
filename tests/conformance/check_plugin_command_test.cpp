// `vilog check-plugin` as a subprocess: its exit codes 0 (all pass), 1 (a check fails),
// 2 (the library cannot be loaded, or a bad fixture).
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "conformance_test_paths.h"

namespace vilog::conformance {
namespace {

namespace fs = std::filesystem;

struct CommandRun {
  int code = -1;
  std::string out;
};

CommandRun runVilog(const std::string& arguments) {
  const std::string command = std::string(VILOG_EXECUTABLE) + " " + arguments + " 2>&1";
  CommandRun result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) result.out += buffer;
  const int status = pclose(pipe);
  result.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

TEST(CheckPluginCommand, Chi2ExitsZero) {
  const CommandRun r = runVilog("check-plugin " + test::realPlugin("chi2").string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("PASS  policy.keeps_imu_and_prior"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0 failed"), std::string::npos) << r.out;
}

TEST(CheckPluginCommand, FailingCheckExitsOne) {
  const CommandRun r = runVilog("check-plugin " + test::brokenPlugin("removes_imu").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("FAIL  policy.keeps_imu_and_prior"), std::string::npos) << r.out;
}

TEST(CheckPluginCommand, UnloadableLibraryExitsTwo) {
  const fs::path file = fs::temp_directory_path() / ("vilog_check_plugin_garbage_" + std::to_string(::getpid()) + ".so");
  std::ofstream(file) << "not a shared library\n";
  const CommandRun r = runVilog("check-plugin " + file.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("cannot be loaded"), std::string::npos) << r.out;
  fs::remove(file);
}

TEST(CheckPluginCommand, BadFixtureExitsTwo) {
  const fs::path fixture = fs::temp_directory_path() / ("vilog_check_plugin_fixture_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(fixture) << "source: {}\n";  // no sensors
  const CommandRun r = runVilog("check-plugin " + test::realPlugin("chi2").string() + " --fixture " + fixture.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("sensors"), std::string::npos) << r.out;
  fs::remove(fixture);
}

TEST(CheckPluginCommand, SensorFixtureTheKernelRefusesExitsTwo) {
  // --set reaches the sensor's fixture, validated as `vilog run` validates a config.
  const std::string fixture = std::string(VILOG_SOURCE_DIR) + "/configs/conformance/gnss.yaml";
  const CommandRun r = runVilog("check-plugin " + test::realPlugin("gnss").string() + " --fixture " +
                                fixture + " --set estimator.no_such_key=1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("estimator.no_such_key"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace vilog::conformance
