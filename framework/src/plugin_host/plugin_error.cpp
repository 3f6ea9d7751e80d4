#include "plugin_host/plugin_error.h"

#include <utility>

namespace vilog::kernel {

PluginError::PluginError(const std::string& message)
    : std::runtime_error(message), reason_(message) {}

PluginError::PluginError(std::string file, std::string reason)
    : std::runtime_error(file + ": " + reason), file_(std::move(file)), reason_(std::move(reason)) {}

PluginError::~PluginError() = default;

PluginCallError::PluginCallError(std::string plugin, std::string call, std::string message)
    : std::runtime_error("plugin " + plugin + " failed in " + call + ": " + message),
      plugin_(std::move(plugin)),
      call_(std::move(call)),
      message_(std::move(message)) {}

PluginCallError::~PluginCallError() = default;

}  // namespace vilog::kernel
