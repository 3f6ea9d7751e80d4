#include "kit_paths.h"

#include <dlfcn.h>

#include <string>
#include <system_error>

namespace vilog::conformance {

std::optional<std::filesystem::path> installedPluginDir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&installedPluginDir), &info) == 0 ||
      info.dli_fname == nullptr) {
    return std::nullopt;
  }
  const std::filesystem::path object(info.dli_fname);
  if (object.filename().string().rfind("libvilog_conformance.so", 0) != 0) return std::nullopt;
  std::error_code ec;
  const std::filesystem::path dir =
      std::filesystem::weakly_canonical(object.parent_path() / "vilog" / "plugins", ec);
  if (ec || !std::filesystem::is_directory(dir, ec)) return std::nullopt;
  return dir;
}

}  // namespace vilog::conformance
