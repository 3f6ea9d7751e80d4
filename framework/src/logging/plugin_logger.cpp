#include "logging/plugin_logger.h"

#include <spdlog/spdlog.h>

namespace vilog::kernel {

void PluginLogger::log(LogLevel level, const std::string& message) const {
  switch (level) {
    case LogLevel::kDebug: spdlog::debug("{}{}", prefix_, message); break;
    case LogLevel::kInfo: spdlog::info("{}{}", prefix_, message); break;
    case LogLevel::kWarn: spdlog::warn("{}{}", prefix_, message); break;
    case LogLevel::kError: spdlog::error("{}{}", prefix_, message); break;
  }
}

}  // namespace vilog::kernel
