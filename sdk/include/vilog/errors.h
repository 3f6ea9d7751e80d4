#pragma once
#include <stdexcept>
#include <string>

#include "vilog/export.h"

namespace vilog {

/// A configuration value is wrong: unknown, duplicated, missing, of the wrong type or out of
/// range. `keyPath()` is the dotted path inside the config ("sensors.cam0.intrinsics.fx");
/// `expected()` says what was expected. Plugins throw it from configure(); the kernel adds the
/// file and line the key came from (or that it came from `--set`) before it reaches the user.
/// The program exits 2 on it.
class VILOG_API ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string key_path, std::string expected);
  ConfigError(std::string key_path, std::string expected, std::string location);
  ~ConfigError() override;
  const std::string& keyPath() const { return key_path_; }
  const std::string& expected() const { return expected_; }
  /// "file.yaml:12" or "--set a.b=c", empty until the kernel fills it in.
  const std::string& location() const { return location_; }

 private:
  std::string key_path_;
  std::string expected_;
  std::string location_;
};

/// Input data is wrong: a missing or truncated file, a malformed line, a NaN or out-of-order
/// measurement. The message names the file, line or time stamp. The program exits 2 on it.
class VILOG_API InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what);
  ~InputError() override;
};

}  // namespace vilog
