#pragma once
// Helpers of the config tests: a temporary folder per test that fixture files are written
// into, and a catcher for the expected ConfigError.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "vilog/errors.h"

namespace vilog::kernel::testing {

/// A fresh folder under the system's temp folder, removed at the end of the test.
class ConfigFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("vilog_config_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
            std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  /// Writes `text` to `relative` inside the folder (creating sub-folders); returns its path.
  std::string write(const std::string& relative, const std::string& text) {
    const std::filesystem::path path = dir_ / relative;
    std::filesystem::create_directories(path.parent_path());
    std::ofstream(path) << text;
    return path.string();
  }

  /// The path of `relative` inside the folder, as loadConfig's messages show it.
  std::string path(const std::string& relative) const { return (dir_ / relative).string(); }

  std::filesystem::path dir_;
};

/// Runs `body`, which must throw ConfigError, and returns the error.
inline ConfigError expectConfigError(const std::function<void()>& body) {
  try {
    body();
  } catch (const ConfigError& error) {
    return error;
  }
  ADD_FAILURE() << "no ConfigError thrown";
  return ConfigError("", "");
}

}  // namespace vilog::kernel::testing
