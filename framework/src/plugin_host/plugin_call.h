#pragma once
#include <string>
#include <utility>

#include "plugin_host/plugin_error.h"
#include "vilog/errors.h"

namespace vilog::kernel {

/// Runs `f` (a call into plugin code) and translates what it throws into the kernel's own
/// exception objects, while the plugin's library is still loaded: the caller must hold a
/// shared_ptr to the plugin object for the whole call (capture it in `f`), so that the plugin's
/// exception object (whose type, vtable and destructor may live in the plugin) is destroyed
/// before the library can go. What reaches the caller holds only copied strings:
///   vilog::ConfigError  rethrown as a fresh ConfigError with the same key path, expected and
///                       location (exit 2 on the key the plugin named);
///   vilog::InputError   rethrown as a fresh InputError, prefixed "<plugin>: ";
///   PluginError, PluginCallError (kernel code called back from the plugin) pass through;
///   anything else       PluginCallError(plugin, what, message).
/// `plugin` names the instance for messages ("sensors.cam0 (camera)"); `what` the call
/// ("configure()").
template <class F>
auto callPlugin(const std::string& plugin, const char* what, F&& f) -> decltype(f()) {
  try {
    return std::forward<F>(f)();
  } catch (const ConfigError& e) {
    throw ConfigError(e.keyPath(), e.expected(), e.location());
  } catch (const InputError& e) {
    throw InputError(plugin + ": " + e.what());
  } catch (const PluginError&) {
    throw;
  } catch (const PluginCallError&) {
    throw;
  } catch (const std::exception& e) {
    throw PluginCallError(plugin, what, e.what());
  } catch (...) {
    throw PluginCallError(plugin, what, "an exception that is not a std::exception");
  }
}

}  // namespace vilog::kernel
