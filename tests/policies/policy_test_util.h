#pragma once
// Helpers shared by the policy tests: a plugin context, configuring a policy from YAML text,
// the key path of the ConfigError a configuration throws, and degraded-pair lists.
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "vilog/elastic_policy.h"
#include "vilog/errors.h"
#include "vilog/plugin.h"

namespace vilog::policies::testing {

inline PluginContext context() {
  PluginContext c;
  c.instance = "policy";
  c.config_path = "policy";
  return c;
}

template <class Policy>
Policy configuredPolicy(const std::string& yaml) {
  Policy policy;
  policy.configure(YAML::Load(yaml), context());
  return policy;
}

// The key path of the ConfigError that configure() throws for `yaml`, or "" when none.
template <class Policy>
std::string configErrorPathOf(const std::string& yaml) {
  Policy policy;
  try {
    policy.configure(YAML::Load(yaml), context());
  } catch (const ConfigError& e) {
    EXPECT_FALSE(e.expected().empty());
    return e.keyPath();
  }
  return "";
}

inline std::vector<DegradedPair> pairs(
    std::initializer_list<std::pair<Modality, KeyframeId>> list) {
  std::vector<DegradedPair> out;
  for (const auto& [m, kf] : list) out.push_back({m, kf});
  return out;
}

using Ids = std::vector<FactorId>;

}  // namespace vilog::policies::testing
