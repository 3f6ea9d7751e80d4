#pragma once
#include <string>

#include "vilog/export.h"

namespace vilog {

enum class LogLevel { kDebug, kInfo, kWarn, kError };

/// The log a plugin writes to. The kernel routes it to its own logger (spdlog), prefixed with the
/// plugin instance's name, so `--verbose` / `--quiet` apply to plugins too.
class VILOG_API Logger {
 public:
  virtual ~Logger();
  virtual void log(LogLevel level, const std::string& message) const = 0;
  void debug(const std::string& m) const { log(LogLevel::kDebug, m); }
  void info(const std::string& m) const { log(LogLevel::kInfo, m); }
  void warn(const std::string& m) const { log(LogLevel::kWarn, m); }
  void error(const std::string& m) const { log(LogLevel::kError, m); }
};

}  // namespace vilog
