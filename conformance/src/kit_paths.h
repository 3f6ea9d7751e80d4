#pragma once
#include <filesystem>
#include <optional>

namespace vilog::conformance {

/// The plugin folder of the install the kit's shared library belongs to: <libdir>/vilog/plugins
/// beside libvilog_conformance.so, when the kit runs from that library and the folder exists
/// (an out-of-tree plugin's test, whose program is not the installed `vilog`: the kernel's
/// search path finds the install's plugins relative to the program). Nothing in the static kit.
std::optional<std::filesystem::path> installedPluginDir();

}  // namespace vilog::conformance
