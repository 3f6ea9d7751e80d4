// The three built policy libraries, opened the way the loader opens them (Boost.DLL,
// rtld_now | rtld_local): descriptor record, kind and name, factory, a configured decision.
#include <memory>
#include <ostream>
#include <string>

#include <boost/dll/shared_library.hpp>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "vilog/elastic_policy.h"
#include "vilog/plugin.h"
#include "vilog/plugin_descriptor.h"
#include "vilog/register_plugin.h"

namespace vilog {
namespace {

struct Expected {
  const char* file;
  const char* name;
};

// gtest prints the parameter of a failing case with this.
void PrintTo(const Expected& e, std::ostream* os) { *os << e.name << " (" << e.file << ")"; }

class PolicyPluginLoad : public ::testing::TestWithParam<Expected> {};

TEST_P(PolicyPluginLoad, DescriptorAndFactory) {
  const Expected expected = GetParam();
  const std::string path = std::string(VILOG_TEST_PLUGIN_DIR) + "/" + expected.file;
  boost::dll::shared_library library(path, boost::dll::load_mode::rtld_now |
                                               boost::dll::load_mode::rtld_local);
  const auto& descriptor = library.get<const VilogPluginDescriptor>("vilog_plugin_descriptor");
  EXPECT_EQ(descriptor.magic, kVilogDescriptorMagic);
  EXPECT_EQ(descriptor.kind, static_cast<std::uint32_t>(PluginKind::kPolicy));
  EXPECT_EQ(std::string(descriptor.name), expected.name);
  EXPECT_EQ(std::string(descriptor.version), "1.0.0");
  EXPECT_FALSE(std::string(descriptor.summary).empty());

  auto& create = library.get_alias<detail::PluginFactory>("vilog_create_plugin");
  {
    std::unique_ptr<Plugin> plugin = create();
    ASSERT_NE(plugin, nullptr);
    auto* policy = dynamic_cast<ElasticPolicy*>(plugin.get());
    ASSERT_NE(policy, nullptr);
    PluginContext context;
    context.config_path = "policy";
    policy->configure(YAML::Load(plugin->exampleParameters()), context);
    FactorResidual imu;
    imu.id = 1;
    imu.modality = modality::kImu;
    imu.dim = 15;
    imu.d2 = 1e12;
    const PolicyDecision d = policy->decide({imu}, PolicyWindow{});
    EXPECT_TRUE(d.remove.empty());
  }  // the object goes before the library
}

INSTANTIATE_TEST_SUITE_P(Policies, PolicyPluginLoad,
                         ::testing::Values(Expected{"libvilog_plugin_chi2.so", "chi2"},
                                           Expected{"libvilog_plugin_keep_all.so", "keep_all"},
                                           Expected{"libvilog_plugin_schedule.so", "schedule"}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace vilog
