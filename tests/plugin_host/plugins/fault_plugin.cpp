// Test plugins with one fault each, selected by compile definitions from the test's
// CMakeLists.txt. The ABI faults write the descriptor by hand: the SDK's record with one field
// altered (VILOG_TEST_FIELD / VILOG_TEST_VALUE, or VILOG_TEST_NAME_LITERAL for the name), still
// constant-initialised, plus the factory alias exactly as VILOG_REGISTER_PLUGIN writes it.
//   VILOG_TEST_NO_DESCRIPTOR       exports the factory only
//   VILOG_TEST_FACTORY_THROWS      the constructor throws std::runtime_error
//   VILOG_TEST_CONFIGURE_THROWS    configure() throws std::logic_error (not a ConfigError)
//   VILOG_TEST_CONFIG_ERROR        configure() throws vilog::ConfigError("policy.answer", ...)
//   VILOG_TEST_PLUGIN_KIND         the descriptor's kind (default: policy)
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <boost/config.hpp>
#include <boost/dll/alias.hpp>

#include "vilog/elastic_policy.h"
#include "vilog/errors.h"
#include "vilog/plugin_descriptor.h"

namespace vilog_test {

class FaultPolicy final : public vilog::ElasticPolicy {
 public:
  FaultPolicy() {
#ifdef VILOG_TEST_FACTORY_THROWS
    throw std::runtime_error("fault plugin: cannot construct (VILOG_TEST_FACTORY_THROWS)");
#endif
  }
  vilog::ParamSchema parameters() const override { return {}; }
  void configure(const YAML::Node& params, const vilog::PluginContext& context) override {
#ifdef VILOG_TEST_CONFIGURE_THROWS
    throw std::logic_error("fault plugin: configure() refuses to work");
#endif
#ifdef VILOG_TEST_CONFIG_ERROR
    throw vilog::ConfigError(context.config_path + ".answer", "the answer is 42");
#endif
  }
  vilog::PolicyDecision decide(const std::vector<vilog::FactorResidual>& factors,
                               const vilog::PolicyWindow& window) override {
    return {};
  }
};

std::unique_ptr<vilog::Plugin> createFaultPlugin() { return std::make_unique<FaultPolicy>(); }

#ifndef VILOG_TEST_PLUGIN_KIND
#define VILOG_TEST_PLUGIN_KIND 2
#endif

constexpr VilogPluginDescriptor faultyDescriptor() {
  VilogPluginDescriptor d = vilog::makeDescriptor(VILOG_TEST_PLUGIN_KIND, VILOG_TEST_NAME, "0.0.1",
                                                  "test plugin with a fault");
#ifdef VILOG_TEST_FIELD
  d.VILOG_TEST_FIELD = VILOG_TEST_VALUE;
#endif
#ifdef VILOG_TEST_NULL_NAME
  d.name = nullptr;
#endif
  return d;
}

}  // namespace vilog_test

#ifndef VILOG_TEST_NO_DESCRIPTOR
extern "C" BOOST_SYMBOL_EXPORT const VilogPluginDescriptor vilog_plugin_descriptor;
extern "C" const VilogPluginDescriptor vilog_plugin_descriptor = vilog_test::faultyDescriptor();
#endif

BOOST_DLL_ALIAS(vilog_test::createFaultPlugin, vilog_create_plugin)
