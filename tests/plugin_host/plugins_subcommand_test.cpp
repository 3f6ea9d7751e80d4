// `vilog plugins` run as a separate process, as a user runs it.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_plugins.h"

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
