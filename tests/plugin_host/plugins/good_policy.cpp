// A trivial, well-formed test plugin: an ElasticPolicy that culls nothing, registered with the
// SDK's VILOG_REGISTER_PLUGIN. Built twice: as "test_good" 1.0.0 and, in another folder, as a
// duplicate of the same name with version 2.0.0 (VILOG_TEST_VERSION). VILOG_TEST_NAME and
// VILOG_TEST_VERSION come from the test's CMakeLists.txt.
#include <string>
#include <vector>

#include "vilog/register_plugin.h"

namespace vilog_test {

class GoodPolicy final : public vilog::ElasticPolicy {
 public:
  vilog::ParamSchema parameters() const override {
    return {vilog::ParamSpec::integer("answer", "the answer the policy expects").withDefault("42"),
            vilog::ParamSpec::real("threshold", "D above which a keyframe is degraded")
                .withDefault("100.0")
                .greaterThan(0.0)};
  }
  std::string exampleParameters() const override { return "{ answer: 42 }"; }
  void configure(const YAML::Node& params, const vilog::PluginContext& context) override {
    threshold_ = params["threshold"].as<double>();
  }
  // Removes nothing, declares as degraded the keyframe of every factor whose D exceeds
  // `threshold` (100 unless configured):
  // enough behaviour for the tests to see the object's code run.
  vilog::PolicyDecision decide(const std::vector<vilog::FactorResidual>& factors,
                               const vilog::PolicyWindow& window) override {
    vilog::PolicyDecision decision;
    for (const vilog::FactorResidual& f : factors) {
      if (f.d2 > threshold_) decision.degraded.push_back({f.modality, f.keyframe});
    }
    return decision;
  }

 private:
  double threshold_ = 100.0;
};

}  // namespace vilog_test

VILOG_REGISTER_PLUGIN(vilog_test::GoodPolicy, VILOG_TEST_NAME, VILOG_TEST_VERSION,
                      "test plugin: a policy that culls nothing")
