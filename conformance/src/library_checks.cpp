#include "vilog/conformance/library_checks.h"

#include <dlfcn.h>

#include <memory>
#include <string>
#include <system_error>

#include <boost/dll/shared_library.hpp>

#include "plugin_host/plugin_descriptor_check.h"
#include "plugin_host/plugin_error.h"
#include "plugin_host/plugin_host.h"
#include "vilog/plugin_descriptor.h"
#include "vilog/version.h"

namespace vilog::conformance {
namespace fs = std::filesystem;

namespace {

bool sameFile(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  const bool same = fs::equivalent(a, b, ec);
  return !ec && same;
}

void checkIdentity(const kernel::PluginInfo& info, Report& report) {
  std::string problems;
  if (info.name.empty()) problems += "the name is empty; ";
  if (info.version.empty()) problems += "the version is empty; ";
  const auto kind = static_cast<unsigned>(info.kind);
  if (kind < 1 || kind > 3) problems += "the kind " + std::to_string(kind) + " is not known; ";
  if (!problems.empty()) {
    problems.resize(problems.size() - 2);
    report.fail("library.identity", problems);
    return;
  }
  std::string message = "plugin '" + info.name + "', kind " + toString(info.kind) + ", version " +
                        info.version;
  if (info.summary.empty()) message += " (no summary: `vilog plugins` will show none)";
  report.pass("library.identity", message);
}

void checkUnload(const fs::path& file, int cycles, bool loaded_before, Report& report) {
  if (loaded_before) {
    report.skip("library.unload",
                "the library was already loaded in this process before the check; its unload "
                "cannot be observed");
    return;
  }
  for (int cycle = 1; cycle <= cycles; ++cycle) {
    try {
      auto library = std::make_unique<kernel::PluginLibrary>(kernel::PluginLibrary::open(file));
      std::shared_ptr<Plugin> object = library->createInstance();
      if (!isLibraryLoaded(file)) {
        report.fail("library.unload", "cycle " + std::to_string(cycle) +
                                          ": the library is not loaded while an object lives");
        return;
      }
      object.reset();
      library.reset();
    } catch (const std::exception& e) {
      report.fail("library.unload", "cycle " + std::to_string(cycle) + ": " + e.what());
      return;
    }
    if (isLibraryLoaded(file)) {
      report.fail("library.unload",
                  "cycle " + std::to_string(cycle) +
                      ": the library is still loaded after its last object and handle are gone "
                      "(STB_GNU_UNIQUE symbols? build with -fno-gnu-unique, see "
                      "vilog_add_plugin; or a thread or atexit handler of the plugin holds it)");
      return;
    }
  }
  report.pass("library.unload", std::to_string(cycles) +
                                    " cycles of load, create, destroy, unload; dlopen(RTLD_NOLOAD) "
                                    "finds the library gone after each");
}

void checkUniqueName(const fs::path& file, const kernel::PluginInfo& info,
                     const std::vector<kernel::SearchDir>& search_path, Report& report) {
  const kernel::PluginHost host(search_path);
  std::vector<std::string> others;
  for (const kernel::PluginInfo& found : host.plugins()) {
    if (found.name == info.name && !sameFile(found.file, file)) others.push_back(found.file.string());
  }
  const std::string duplicate_prefix = "duplicate plugin name '" + info.name + "'";
  for (const kernel::RefusedFile& refused : host.refused()) {
    if (refused.reason.compare(0, duplicate_prefix.size(), duplicate_prefix) == 0 &&
        !sameFile(refused.file, file)) {
      others.push_back(refused.file.string());
    }
  }
  std::string folders;
  for (const kernel::ScannedDir& dir : host.searchPath()) {
    folders += (folders.empty() ? "" : ", ") + dir.dir.dir.string();
  }
  if (others.empty()) {
    report.pass("library.unique_name", "no other plugin named '" + info.name +
                                           "' on the search path (" +
                                           (folders.empty() ? std::string("empty") : folders) + ")");
    return;
  }
  std::string list;
  for (const std::string& other : others) list += (list.empty() ? "" : ", ") + other;
  report.fail("library.unique_name",
              "other files on the search path also provide a plugin named '" + info.name +
                  "': " + list,
              others);
}

}  // namespace

bool isLibraryLoaded(const fs::path& file) {
  void* handle = dlopen(file.c_str(), RTLD_NOLOAD | RTLD_NOW);
  if (handle == nullptr) return false;
  dlclose(handle);
  return true;
}

std::optional<kernel::PluginInfo> checkLibrary(const fs::path& given_file,
                                               const LibraryCheckOptions& options,
                                               Report& report) {
  std::error_code ec;
  fs::path file = fs::weakly_canonical(fs::absolute(given_file), ec);
  if (ec) file = fs::absolute(given_file);

  // Observed before this function opens the file itself.
  const bool loaded_before = isLibraryLoaded(file);
  kernel::PluginInfo info;
  try {
    const kernel::PluginLibrary library = kernel::PluginLibrary::open(file);
    info = library.info();
    report.pass("library.load", "accepted by the plugin host: " + file.string());
    const auto& descriptor =
        library.library()->get<const VilogPluginDescriptor>("vilog_plugin_descriptor");
    if (const auto problem = kernel::descriptorProblem(descriptor)) {
      report.fail("library.abi_record", *problem);
    } else {
      report.pass("library.abi_record",
                  "ABI " + std::to_string(descriptor.abi_major) + "." +
                      std::to_string(descriptor.abi_minor) + " (kernel " +
                      std::to_string(kAbiMajor) + "." + std::to_string(kAbiMinor) +
                      "), SDK " + info.sdk_version + ", build fingerprint matches");
    }
  } catch (const kernel::PluginError& e) {
    report.fail("library.load", e.what());
    return std::nullopt;
  } catch (const std::exception& e) {
    report.fail("library.load", file.string() + ": " + e.what());
    return std::nullopt;
  }
  checkIdentity(info, report);
  checkUnload(file, options.load_cycles, loaded_before, report);
  try {
    checkUniqueName(file, info, options.search_path, report);
  } catch (const std::exception& e) {
    report.fail("library.unique_name", std::string("the search path cannot be scanned: ") + e.what());
  }
  return info;
}

}  // namespace vilog::conformance
