#pragma once
#include <string>

#include "vilog/logger.h"

namespace vilog::conformance {

/// A Logger that drops everything: the kit configures plugins hundreds of times and their
/// logs would drown the report.
class SilentLogger final : public Logger {
 public:
  void log(LogLevel /*level*/, const std::string& /*message*/) const override {}

  /// One shared instance: it holds no state, so sharing it is harmless.
  static const SilentLogger& instance() {
    static const SilentLogger logger;
    return logger;
  }
};

}  // namespace vilog::conformance
