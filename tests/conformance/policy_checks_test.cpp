// The generated factor windows and the policy checks on policies written here, each with one
// fault the matching check must find.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>

#include <gtest/gtest.h>

#include "vilog/conformance/factor_set_generator.h"
#include "vilog/conformance/policy_checks.h"

namespace vilog::conformance {
namespace {

TEST(FactorSetGenerator, ReproducibleAndRich) {
  const auto a = generateFactorWindows(7);
  const auto b = generateFactorWindows(7);
  ASSERT_EQ(a.size(), 12u);
  std::map<Modality, int> per_modality;
  int imu_outliers = 0;
  for (std::size_t w = 0; w < a.size(); ++w) {
    ASSERT_EQ(a[w].factors.size(), b[w].factors.size());
    std::set<FactorId> ids;
    for (std::size_t i = 0; i < a[w].factors.size(); ++i) {
      const FactorResidual& f = a[w].factors[i];
      EXPECT_EQ(f.id, b[w].factors[i].id);
      EXPECT_EQ(f.d2, b[w].factors[i].d2);
      EXPECT_TRUE(ids.insert(f.id).second) << "duplicate id " << f.id;
      EXPECT_TRUE(std::isfinite(f.d2) && f.d2 >= 0);
      ++per_modality[f.modality];
      if (f.modality == modality::kImu && f.d2 > 100) ++imu_outliers;
    }
  }
  for (Modality m : {'I', 'P', 'V', 'L', 'G'}) EXPECT_GT(per_modality[m], 0) << m;
  EXPECT_GT(imu_outliers, 0);
  EXPECT_NE(generateFactorWindows(8)[0].factors.size() + generateFactorWindows(9)[0].factors.size(),
            2 * a[0].factors.size());  // another seed, other windows (not a strict law, a sanity check)

  const auto bad = withNonFiniteResiduals(a, 7);
  int non_finite = 0;
  for (const auto& w : bad) {
    for (const auto& f : w.factors) non_finite += std::isfinite(f.d2) ? 0 : 1;
  }
  EXPECT_GT(non_finite, 0);
  const GeneratedWindow s = shuffled(a[3], 1);
  ASSERT_EQ(s.factors.size(), a[3].factors.size());
  EXPECT_FALSE(std::equal(s.factors.begin(), s.factors.end(), a[3].factors.begin(),
                          [](const FactorResidual& x, const FactorResidual& y) { return x.id == y.id; }));
}

// A threshold policy with optional faults.
class TestPolicy final : public ElasticPolicy {
 public:
  enum class Fault { kNone, kUnknownId, kUnknownPair, kThrowsOnNaN, kFirstInInputOrder, kRemovesOnEmpty };
  explicit TestPolicy(Fault fault) : fault_(fault) {}
  ParamSchema parameters() const override { return {}; }
  void configure(const YAML::Node&, const PluginContext&) override {}
  PolicyDecision decide(const std::vector<FactorResidual>& factors, const PolicyWindow&) override {
    PolicyDecision d;
    if (factors.empty() && fault_ == Fault::kRemovesOnEmpty) d.remove.push_back(1);
    for (const FactorResidual& f : factors) {
      if (std::isnan(f.d2) && fault_ == Fault::kThrowsOnNaN) throw std::runtime_error("NaN residual");
      if (f.modality == modality::kImu || f.modality == modality::kPrior) continue;
      if (f.d2 > 30.0 * f.dim) d.remove.push_back(f.id);
    }
    if (fault_ == Fault::kFirstInInputOrder) {
      for (const FactorResidual& f : factors) {
        if (f.modality == modality::kVisual) {
          d.remove.push_back(f.id);
          break;
        }
      }
    }
    std::sort(d.remove.begin(), d.remove.end());
    d.remove.erase(std::unique(d.remove.begin(), d.remove.end()), d.remove.end());
    if (fault_ == Fault::kUnknownId && !factors.empty()) d.remove.push_back(999999999);
    if (fault_ == Fault::kUnknownPair && !factors.empty()) d.degraded.push_back({'V', 424242});
    return d;
  }

 private:
  Fault fault_;
};

Report run(TestPolicy::Fault fault) {
  Report report;
  checkPolicy([fault] { return std::make_shared<TestPolicy>(fault); }, PolicyCheckOptions{}, report);
  return report;
}

TEST(CheckPolicy, CorrectPolicyPasses) {
  const Report report = run(TestPolicy::Fault::kNone);
  EXPECT_TRUE(report.allPassed()) << report.format();
  EXPECT_EQ(report.count(Outcome::kPass), 8u) << report.format();
}

TEST(CheckPolicy, EachFaultFailsItsCheck) {
  EXPECT_EQ(run(TestPolicy::Fault::kUnknownId).outcomeOf("policy.removes_existing"), Outcome::kFail);
  EXPECT_EQ(run(TestPolicy::Fault::kUnknownPair).outcomeOf("policy.degraded_pairs_exist"),
            Outcome::kFail);
  const Report nan = run(TestPolicy::Fault::kThrowsOnNaN);
  EXPECT_EQ(nan.outcomeOf("policy.non_finite_residuals"), Outcome::kFail);
  EXPECT_EQ(nan.outcomeOf("policy.deterministic"), Outcome::kPass);
  const Report order = run(TestPolicy::Fault::kFirstInInputOrder);
  EXPECT_EQ(order.outcomeOf("policy.order_independent"), Outcome::kFail) << order.format();
  EXPECT_EQ(order.outcomeOf("policy.deterministic"), Outcome::kPass);
  EXPECT_EQ(run(TestPolicy::Fault::kRemovesOnEmpty).outcomeOf("policy.empty_window"), Outcome::kFail);
}

}  // namespace
}  // namespace vilog::conformance
