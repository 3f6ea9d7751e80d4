#pragma once
#include <string>

#include "vilog/logger.h"

namespace vilog::kernel {

/// The kernel's implementation of the SDK's Logger: forwards to spdlog's default logger with the
/// plugin instance's name as a prefix ("[cam0] lost 12 tracks"), so the program's --verbose and
/// --quiet apply to plugins too.
class PluginLogger final : public Logger {
 public:
  explicit PluginLogger(std::string instance) : prefix_("[" + std::move(instance) + "] ") {}
  void log(LogLevel level, const std::string& message) const override;

 private:
  std::string prefix_;
};

}  // namespace vilog::kernel
