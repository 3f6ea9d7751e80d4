#pragma once
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "plugin_host/plugin_error.h"
#include "plugin_host/plugin_library.h"
#include "plugin_host/plugin_search_path.h"
#include "vilog/elastic_policy.h"
#include "vilog/plugin.h"
#include "vilog/sensor_plugin.h"
#include "vilog/source_plugin.h"

namespace vilog::kernel {

/// A file of the search path the host did not accept, and why (the reason names the field of
/// the ABI record, or the other file of a duplicate name).
struct RefusedFile {
  std::filesystem::path file;
  std::string reason;
};

/// A folder of the search path as the host scanned it.
struct ScannedDir {
  SearchDir dir;
  bool exists = false;
};

/// The kind of plugin an SDK interface is (SensorPlugin, ElasticPolicy, SourcePlugin).
template <class T>
constexpr PluginKind pluginKindFor() {
  static_assert(std::is_same_v<T, SensorPlugin> || std::is_same_v<T, ElasticPolicy> ||
                    std::is_same_v<T, SourcePlugin>,
                "T is one of vilog::SensorPlugin, vilog::ElasticPolicy, vilog::SourcePlugin");
  if constexpr (std::is_same_v<T, SensorPlugin>) {
    return PluginKind::kSensor;
  } else if constexpr (std::is_same_v<T, ElasticPolicy>) {
    return PluginKind::kPolicy;
  } else {
    return PluginKind::kSource;
  }
}

/// The plugins of one run: scans the search path once, keeps the accepted libraries loaded and
/// creates plugin instances by name.
///
/// Scanning: every folder in order, its regular files named `*.so` sorted by name (not
/// recursive). Each is opened and checked (PluginLibrary::open); a file that fails is refused
/// with the reason. A second file with the name of a plugin already found is refused naming
/// both files: the first one in search order wins. The same file reached twice (a symlink, a
/// folder listed twice) is scanned once.
///
/// Lifetime: no singletons. The host is an object the run owns; declare it BEFORE (so it is
/// destroyed AFTER) everything the plugins made: the graph and its factors, the policy, the
/// sensors, the source, any std::function or service a plugin handed out. The objects create()
/// returns hold their library themselves (their deleter owns a reference), so they also stay
/// valid after the host is gone; a library is unloaded when the host and the last such object
/// are gone. Plugin exceptions must be caught while the library is loaded: use callPlugin.
/// Not thread-safe.
class PluginHost {
 public:
  /// Scans `search_path` (see pluginSearchPath). Never throws for a bad file: it is refused.
  explicit PluginHost(const std::vector<SearchDir>& search_path);
  ~PluginHost();
  PluginHost(const PluginHost&) = delete;
  PluginHost& operator=(const PluginHost&) = delete;
  PluginHost(PluginHost&&) noexcept;
  PluginHost& operator=(PluginHost&&) noexcept;

  /// The folders scanned, in order, and whether each exists.
  const std::vector<ScannedDir>& searchPath() const { return search_path_; }

  /// The plugins found, in search order.
  std::vector<PluginInfo> plugins() const;

  /// The files refused, in search order.
  const std::vector<RefusedFile>& refused() const { return refused_; }

  /// The plugin of that name, or null.
  const PluginInfo* find(const std::string& name) const;

  /// A new instance of plugin `name`, checked to be of `expected_kind` (any kind when nullopt).
  /// Throws PluginError: no plugin of that name (the message lists the plugins found and the
  /// refused files whose name mentions it); the plugin is of another kind (the message names
  /// the file, the plugin's kind and the expected one); its factory threw or returned null.
  std::shared_ptr<Plugin> createPlugin(const std::string& name,
                                       std::optional<PluginKind> expected_kind) const;

  /// A new instance of plugin `name` as the SDK interface T (vilog::SensorPlugin,
  /// vilog::ElasticPolicy or vilog::SourcePlugin), checked to be of `expected_kind`. The
  /// returned pointer keeps the library loaded (see the class comment). Throws PluginError as
  /// createPlugin does, and when the object is not a T although its record says it is.
  template <class T>
  std::shared_ptr<T> create(const std::string& name, PluginKind expected_kind) const {
    std::shared_ptr<T> typed = std::dynamic_pointer_cast<T>(createPlugin(name, expected_kind));
    if (!typed) throwNotOfInterface(name, expected_kind);
    return typed;
  }

  /// The same, with the kind T stands for.
  template <class T>
  std::shared_ptr<T> create(const std::string& name) const {
    return create<T>(name, pluginKindFor<T>());
  }

 private:
  void scanFile(const std::filesystem::path& file);
  const PluginLibrary* findLibrary(const std::string& name) const;
  [[noreturn]] void throwNotOfInterface(const std::string& name, PluginKind expected_kind) const;

  std::vector<ScannedDir> search_path_;
  std::vector<PluginLibrary> libraries_;  // the accepted files, in search order, kept loaded
  std::vector<RefusedFile> refused_;
};

}  // namespace vilog::kernel
