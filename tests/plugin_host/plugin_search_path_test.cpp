#include "plugin_host/plugin_search_path.h"

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace vilog::kernel {
namespace {
namespace fs = std::filesystem;

std::vector<std::string> dirs(const std::vector<SearchDir>& path) {
  std::vector<std::string> out;
  for (const SearchDir& d : path) out.push_back(d.dir.string());
  return out;
}

TEST(PluginSearchPath, ConfigPathsFirstThenEnvironmentThenDefaults) {
  const std::vector<SearchDir> path = pluginSearchPath(
      {"rel/plugins", "/abs/one/"}, "/cfg/dir", SearchOrigin::kConfig, "/env/a::/env/b:");
  ASSERT_GE(path.size(), 5u);
  EXPECT_EQ(path[0].dir, fs::path("/cfg/dir/rel/plugins"));
  EXPECT_EQ(path[0].origin, SearchOrigin::kConfig);
  EXPECT_EQ(path[1].dir, fs::path("/abs/one"));
  EXPECT_EQ(path[1].origin, SearchOrigin::kConfig);
  EXPECT_EQ(path[2].dir, fs::path("/env/a"));
  EXPECT_EQ(path[2].origin, SearchOrigin::kEnvironment);
  EXPECT_EQ(path[3].dir, fs::path("/env/b"));
  EXPECT_EQ(path[3].origin, SearchOrigin::kEnvironment);
  // The defaults close the path. This test program lives in the build's bin/, so the default is
  // the build tree's plugin folder and nothing of an install (an installed program instead gets
  // <its folder>/../lib/vilog/plugins and the configured install prefix).
  ASSERT_TRUE(fs::is_directory(VILOG_BUILD_PLUGIN_DIR));
  EXPECT_EQ(path.size(), 5u) << ::testing::PrintToString(dirs(path));
  EXPECT_EQ(path.back().origin, SearchOrigin::kBuildTree);
  EXPECT_TRUE(fs::equivalent(path.back().dir, VILOG_BUILD_PLUGIN_DIR));
  for (const SearchDir& d : path) EXPECT_NE(d.origin, SearchOrigin::kInstall) << d.dir;
}

TEST(PluginSearchPath, UnsetEnvironmentAddsNothing) {
  const std::vector<SearchDir> with_env =
      pluginSearchPath({"/x"}, "/", SearchOrigin::kCommandLine, "/env/a");
  const std::vector<SearchDir> without =
      pluginSearchPath({"/x"}, "/", SearchOrigin::kCommandLine, nullptr);
  EXPECT_EQ(with_env.size(), without.size() + 1);
  EXPECT_EQ(without[0].dir, fs::path("/x"));
  EXPECT_EQ(without[0].origin, SearchOrigin::kCommandLine);
  EXPECT_NE(without[1].origin, SearchOrigin::kEnvironment);
}

TEST(PluginSearchPath, RelativeEnvironmentEntriesResolveAgainstTheWorkingDirectory) {
  const std::vector<SearchDir> path = pluginSearchPath({}, "/cfg", SearchOrigin::kConfig, "here");
  ASSERT_FALSE(path.empty());
  EXPECT_EQ(path[0].dir, (fs::current_path() / "here").lexically_normal());
}

TEST(PluginSearchPath, AFolderListedTwiceKeepsItsFirstPlace) {
  const std::vector<SearchDir> path = pluginSearchPath(
      {"/a/b", "/a/./b/", "/c"}, "/", SearchOrigin::kConfig, "/c:/a/b:/d");
  const std::vector<std::string> d = dirs(path);
  ASSERT_GE(d.size(), 4u);
  EXPECT_EQ(d[0], "/a/b");
  EXPECT_EQ(d[1], "/c");
  EXPECT_EQ(d[2], "/d");
  EXPECT_EQ(path[2].origin, SearchOrigin::kEnvironment);
  EXPECT_EQ(std::count(d.begin(), d.end(), "/a/b"), 1);
}

TEST(PluginSearchPath, OriginsHaveNames) {
  EXPECT_STREQ(toString(SearchOrigin::kConfig), "plugin_paths");
  EXPECT_STREQ(toString(SearchOrigin::kEnvironment), "VILOG_PLUGIN_PATH");
  EXPECT_STREQ(toString(SearchOrigin::kCommandLine), "--path");
}

}  // namespace
}  // namespace vilog::kernel
