// A small threshold policy the conformance tests build in several variants, each with one
// deliberate fault the kit must find (compile definitions, see CMakeLists.txt):
//   VILOG_BROKEN_REMOVES_IMU        judges IMU factors like the others (removes IMU outliers);
//   VILOG_BROKEN_NONDETERMINISTIC   also removes one factor chosen by std::random_device;
//   VILOG_BROKEN_LAX_CONFIGURE      configure() takes `gain` as it comes, out of range or not;
//   none of them                    a correct policy ("conformance_good").
// Parameters: gain (a number in [0, 1], default 0.5), mode (a or b, default a).
#include <algorithm>
#include <random>
#include <set>
#include <string>

#include "vilog/elastic_policy.h"
#include "vilog/errors.h"
#include "vilog/register_plugin.h"

namespace vilog::conformance_test {

class BrokenPolicy final : public ElasticPolicy {
 public:
  ParamSchema parameters() const override {
    return {ParamSpec::real("gain", "a number in [0, 1]").withDefault("0.5").range(0.0, 1.0),
            ParamSpec::string("mode", "a or b").withDefault("a").oneOf({"a", "b"})};
  }
  std::string exampleParameters() const override { return "{gain: 0.25, mode: b}"; }

  void configure(const YAML::Node& params, const PluginContext& context) override {
    const std::string prefix = context.config_path.empty() ? "" : context.config_path + ".";
    const YAML::Node gain = params["gain"];
    const YAML::Node mode = params["mode"];
    double value = 0.5;
    if (gain.IsDefined()) {
      if (!gain.IsScalar()) throw ConfigError(prefix + "gain", "a number in [0, 1]");
      try {
        value = gain.as<double>();
      } catch (const YAML::Exception&) {
        throw ConfigError(prefix + "gain", "a number in [0, 1]");
      }
    }
#ifndef VILOG_BROKEN_LAX_CONFIGURE
    if (!(value >= 0.0 && value <= 1.0)) throw ConfigError(prefix + "gain", "a number in [0, 1]");
#endif
    if (mode.IsDefined() && (!mode.IsScalar() || (mode.Scalar() != "a" && mode.Scalar() != "b"))) {
      throw ConfigError(prefix + "mode", "one of a, b");
    }
    gain_ = value;
  }

  PolicyDecision decide(const std::vector<FactorResidual>& factors,
                        const PolicyWindow& /*window*/) override {
    PolicyDecision decision;
    std::set<std::pair<Modality, KeyframeId>> degraded;
    for (const FactorResidual& f : factors) {
#ifndef VILOG_BROKEN_REMOVES_IMU
      if (f.modality == modality::kImu || f.modality == modality::kPrior) continue;
#else
      if (f.modality == modality::kPrior) continue;
#endif
      if (f.d2 > 10.0 * (f.dim + gain_) || f.d2 != f.d2) {
        decision.remove.push_back(f.id);
        degraded.insert({f.modality, f.keyframe});
      }
    }
#ifdef VILOG_BROKEN_NONDETERMINISTIC
    std::vector<FactorId> candidates;
    for (const FactorResidual& f : factors) {
      if (f.modality != modality::kImu && f.modality != modality::kPrior) candidates.push_back(f.id);
    }
    if (!candidates.empty()) {
      std::random_device device;
      decision.remove.push_back(candidates[device() % candidates.size()]);
    }
#endif
    std::sort(decision.remove.begin(), decision.remove.end());
    decision.remove.erase(std::unique(decision.remove.begin(), decision.remove.end()),
                          decision.remove.end());
    for (const auto& [m, kf] : degraded) decision.degraded.push_back({m, kf});
    return decision;
  }

 private:
  double gain_ = 0.5;
};

}  // namespace vilog::conformance_test

VILOG_REGISTER_PLUGIN(vilog::conformance_test::BrokenPolicy, VILOG_BROKEN_NAME, "0.0.1",
                      "a conformance-kit test policy")
