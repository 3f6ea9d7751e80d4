#pragma once
#include <memory>
#include <type_traits>

#include <boost/dll/alias.hpp>

#include "vilog/elastic_policy.h"
#include "vilog/plugin.h"
#include "vilog/plugin_descriptor.h"
#include "vilog/sensor_plugin.h"
#include "vilog/source_plugin.h"

namespace vilog::detail {

/// The kind of a plugin class, from the interface it derives from.
template <class T>
constexpr std::uint32_t pluginKindOf() {
  static_assert(std::is_base_of_v<SensorPlugin, T> || std::is_base_of_v<ElasticPolicy, T> ||
                    std::is_base_of_v<SourcePlugin, T>,
                "a vilog plugin derives from SensorPlugin, ElasticPolicy or SourcePlugin");
  if constexpr (std::is_base_of_v<SensorPlugin, T>) {
    return static_cast<std::uint32_t>(PluginKind::kSensor);
  } else if constexpr (std::is_base_of_v<ElasticPolicy, T>) {
    return static_cast<std::uint32_t>(PluginKind::kPolicy);
  } else {
    return static_cast<std::uint32_t>(PluginKind::kSource);
  }
}

/// The factory signature every plugin library exports under the alias `vilog_create_plugin`.
using PluginFactory = std::unique_ptr<Plugin>();

}  // namespace vilog::detail

/// Registers the one plugin class of a library: exports the constant descriptor record
/// `vilog_plugin_descriptor` (read before any plugin code runs) and the factory alias
/// `vilog_create_plugin` (Boost.DLL). Use it once, at namespace scope, in one source file:
///
///   VILOG_REGISTER_PLUGIN(my::ChiSquarePolicy, "chi2", "1.0.0", "chi-square residual culling")
///
/// The class needs a default constructor; keep constructors cheap and free of side effects
/// (configure() is where work starts). The descriptor is constant-initialised: no code runs
/// when the library is opened.
#define VILOG_REGISTER_PLUGIN(CLASS, NAME, VERSION, SUMMARY)                                  \
  extern "C" BOOST_SYMBOL_EXPORT const VilogPluginDescriptor vilog_plugin_descriptor;         \
  extern "C" const VilogPluginDescriptor vilog_plugin_descriptor = ::vilog::makeDescriptor(    \
      ::vilog::detail::pluginKindOf<CLASS>(), NAME, VERSION, SUMMARY);                        \
  namespace vilog_plugin_registration {                                                       \
  static std::unique_ptr<::vilog::Plugin> createPlugin() { return std::make_unique<CLASS>(); } \
  }                                                                                           \
  BOOST_DLL_ALIAS(vilog_plugin_registration::createPlugin, vilog_create_plugin)
