#pragma once
#include <filesystem>
#include <memory>
#include <string>

#include "vilog/plugin.h"

namespace boost::dll {
class shared_library;
}

namespace vilog::kernel {

/// What a plugin library's ABI record says about it, strings copied (they stay valid after the
/// library is unloaded), and the file it came from.
struct PluginInfo {
  std::string name;
  PluginKind kind = PluginKind::kSensor;
  std::string version;
  std::string summary;
  std::string sdk_version;
  std::filesystem::path file;
};

/// One opened and accepted plugin library.
///
/// open() loads the file with RTLD_NOW | RTLD_LOCAL (boost::dll), reads the exported
/// `vilog_plugin_descriptor` record with shared_library::get before any function of the plugin
/// is called, and checks it against the kernel's (see descriptorProblem); it then checks that
/// the factory alias `vilog_create_plugin` exists. The record must be defined by the file itself
/// (dladdr: dlsym on a handle also searches its dependencies) and its ELF symbol must be large
/// enough for the fields read. Note that dlopen itself runs the library's
/// static constructors: plugins keep no non-trivial globals.
///
/// Copies share the same loaded library (a shared_ptr<boost::dll::shared_library>); the file is
/// unloaded when the last copy, and the last object created from it, are gone.
class PluginLibrary {
 public:
  /// Opens and checks `file`. Throws PluginError naming the file and, for a refused ABI record,
  /// the field: the file cannot be loaded (not a shared library, missing dependency), it
  /// exports no descriptor (not a vilog plugin), a descriptor field does not match, or it
  /// exports no factory.
  static PluginLibrary open(const std::filesystem::path& file);

  /// The record's contents.
  const PluginInfo& info() const { return info_; }

  /// Calls the plugin's factory and hands the new object out as a shared_ptr whose deleter
  /// holds this library: the library stays loaded while the object (or any shared_ptr aliasing
  /// it) lives, whatever happens to the host. A factory that throws or returns null gives a
  /// PluginError naming the file and the plugin's message; nothing escapes uncaught.
  std::shared_ptr<Plugin> createInstance() const;

  /// The loaded library, shared.
  const std::shared_ptr<boost::dll::shared_library>& library() const { return library_; }

 private:
  PluginLibrary(std::shared_ptr<boost::dll::shared_library> library, PluginInfo info);

  std::shared_ptr<boost::dll::shared_library> library_;
  PluginInfo info_;
};

}  // namespace vilog::kernel
