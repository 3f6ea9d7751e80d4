// `vilog plugins` (and `vilog check-plugin` on the host's refused test plugins) run as a
// separate process, as a user runs it.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_plugins.h"
#include "vilog/version.h"

namespace vilog::kernel {
namespace {
using test::testPlugin;
using test::testPluginDir;
using ::testing::HasSubstr;
using ::testing::Not;

struct Result {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

std::string quoted(const std::string& s) { return "'" + s + "'"; }

Result runVilog(const std::string& arguments, const std::string& cwd = "") {
  std::string command = "env -u VILOG_PLUGIN_PATH " + quoted(VILOG_EXECUTABLE) + " " + arguments +
                        " 2>&1";
  if (!cwd.empty()) command = "cd " + quoted(cwd) + " && " + command;
  Result result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

TEST(PluginsSubcommand, ListsThePluginsFoundAndWhyFilesWereRefused) {
  const Result r = runVilog("plugins --path " + quoted(testPluginDir().string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr(testPluginDir().string() + "  (--path)"));
  EXPECT_THAT(r.output, HasSubstr("test_good"));
  EXPECT_THAT(r.output, HasSubstr("1.0.0"));
  EXPECT_THAT(r.output, HasSubstr("test plugin: a policy that culls nothing"));
  EXPECT_THAT(r.output, HasSubstr(testPlugin("good").string()));
  EXPECT_THAT(r.output, HasSubstr("test_source"));
  EXPECT_THAT(r.output, HasSubstr("source"));
  // Every refusal with its file and reason.
  EXPECT_THAT(r.output, HasSubstr(testPlugin("abi_major").string()));
  EXPECT_THAT(r.output, HasSubstr("'abi_major'"));
  EXPECT_THAT(r.output, HasSubstr("'abi_minor'"));
  EXPECT_THAT(r.output, HasSubstr("'sizeof_imu_sample'"));
  EXPECT_THAT(r.output, HasSubstr("'magic'"));
  EXPECT_THAT(r.output, HasSubstr("'kind'"));
  EXPECT_THAT(r.output, HasSubstr("not a vilog plugin"));
  EXPECT_THAT(r.output, HasSubstr(testPlugin("garbage").string()));
}

// A plugin built against SDK ABI 1: listed under the refused files, with its file and a reason
// that says which ABI it was built against and that it must be rebuilt.
TEST(PluginsSubcommand, SaysPlainlyThatAnAbi1PluginMustBeRebuilt) {
  const Result r = runVilog("plugins --path " + quoted(testPluginDir().string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  // The reason is the line below the file's.
  const std::string file_line = "  " + testPlugin("abi1").string() + "\n";
  const std::size_t at = r.output.find(file_line);
  ASSERT_NE(at, std::string::npos) << r.output;
  const std::size_t begin = at + file_line.size();
  const std::string reason = r.output.substr(begin, r.output.find('\n', begin) - begin);
  EXPECT_THAT(reason, HasSubstr("field 'abi_major' of the ABI record is 1, the kernel's is " +
                                std::to_string(kAbiMajor) +
                                ": the plugin was built against vilog SDK ABI 1.x; this vilog is "
                                "ABI " + std::to_string(kAbiMajor) + ".x, SDK " + kSdkVersion +
                                ": rebuild the plugin against this SDK"));
  EXPECT_THAT(r.output, Not(HasSubstr("test_abi1 ")));  // not among the plugins found
}

TEST(CheckPluginSubcommand, RefusesAnAbi1PluginWithExitTwoAndSaysWhy) {
  const Result r = runVilog("check-plugin " + quoted(testPlugin("abi1").string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("the library cannot be loaded"));
  EXPECT_THAT(r.output, HasSubstr(testPlugin("abi1").string()));
  EXPECT_THAT(r.output, HasSubstr("built against vilog SDK ABI 1.x; this vilog is ABI " +
                                  std::to_string(kAbiMajor) + ".x"));
  EXPECT_THAT(r.output, HasSubstr("rebuild the plugin against this SDK"));
  EXPECT_THAT(r.output, Not(HasSubstr("an ABI 1 plugin's factory")));
}

TEST(PluginsSubcommand, ARelativePathIsTakenFromTheWorkingDirectory) {
  const Result r = runVilog("plugins --path plugins", testPluginDir().parent_path().string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr(testPlugin("good").string()));
}

TEST(PluginsSubcommand, ParamsPrintsTheParametersAndTheExample) {
  const Result r =
      runVilog("plugins --path " + quoted(testPluginDir().string()) + " --params test_good");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("test_good"));
  EXPECT_THAT(r.output, HasSubstr("Parameters:"));
  EXPECT_THAT(r.output, HasSubstr("answer"));
  EXPECT_THAT(r.output, HasSubstr("threshold"));
  EXPECT_THAT(r.output, HasSubstr("D above which a keyframe is degraded"));
  EXPECT_THAT(r.output, HasSubstr("{ answer: 42 }"));
  EXPECT_THAT(r.output, Not(HasSubstr("Files refused")));
}

TEST(PluginsSubcommand, ParamsOfAnUnknownPluginExitsTwo) {
  const Result r =
      runVilog("plugins --path " + quoted(testPluginDir().string()) + " --params no_such_plugin");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("no plugin named 'no_such_plugin'"));
}

TEST(PluginsSubcommand, ParamsOfAPluginWhoseFactoryThrowsExitsTwo) {
  const Result r = runVilog("plugins --path " + quoted(testPluginDir().string()) +
                            " --params test_factory_throws");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("cannot construct"));
  EXPECT_THAT(r.output, HasSubstr(testPlugin("factory_throws").string()));
}

}  // namespace
}  // namespace vilog::kernel
