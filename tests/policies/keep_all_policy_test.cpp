// The keep_all policy: never removes or degrades anything, has no parameters.
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "policy_keep_all/keep_all_policy.h"
#include "vilog/errors.h"

namespace vilog::policies {
namespace {

TEST(KeepAllPolicy, RemovesNothingWhateverTheResiduals) {
  KeepAllPolicy policy;
  PluginContext context;
  context.config_path = "policy";
  policy.configure(YAML::Load("{}"), context);
  std::vector<FactorResidual> factors;
  FactorId id = 1;
  for (Modality m : {'V', 'L', 'G', 'I', 'P', 'W'}) {
    for (double d2 : {0.0, 1e12, std::numeric_limits<double>::quiet_NaN(),
                      std::numeric_limits<double>::infinity()}) {
      FactorResidual f;
      f.id = id++;
      f.modality = m;
      f.keyframe = 3;
      f.dim = 2;
      f.d2 = d2;
      factors.push_back(f);
    }
  }
  const PolicyDecision d = policy.decide(factors, {});
  EXPECT_TRUE(d.remove.empty());
  EXPECT_TRUE(d.degraded.empty());
  EXPECT_TRUE(policy.decide({}, {}).remove.empty());
}

TEST(KeepAllPolicy, HasNoParameters) {
  KeepAllPolicy policy;
  EXPECT_TRUE(policy.parameters().empty());
  EXPECT_EQ(policy.exampleParameters(), "{}");
  PluginContext context;
  context.config_path = "policy";
  EXPECT_NO_THROW(policy.configure(YAML::Node(), context));
  EXPECT_NO_THROW(policy.configure(YAML::Load("~"), context));
  try {
    policy.configure(YAML::Load("[1]"), context);
    ADD_FAILURE() << "a sequence was accepted as the policy's node";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.keyPath(), "policy");
  }
}

}  // namespace
}  // namespace vilog::policies
