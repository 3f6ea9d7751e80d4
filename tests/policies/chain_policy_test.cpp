// The kernel's `chain` policy: stages in order, a factor removed by any stage is removed, the
// degraded pairs are the union, later stages see earlier removals in their frames' tallies, and
// the conformance kit checks the chain like any policy.
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "policy/chain_policy.h"
#include "policy_chi2/chi2_policy.h"
#include "policy_schedule/schedule_policy.h"
#include "policy_test_util.h"
#include "vilog/conformance/policy_checks.h"

namespace vilog::kernel {
namespace {

using policies::ChiSquarePolicy;
using policies::SchedulePolicy;
using policies::testing::configuredPolicy;
using Ids = std::vector<FactorId>;

constexpr Timestamp kSecond = 1'000'000'000LL;
constexpr Timestamp kT0 = 1000 * kSecond;

FactorResidual factor(FactorId id, Modality m, const std::string& sensor, KeyframeId kf,
                      double d2, int frame_all = 0) {
  FactorResidual f;
  f.id = id;
  f.modality = m;
  f.sensor = sensor;
  f.keyframe = kf;
  f.stamp = kT0 + kf * kSecond;
  f.dim = 1;
  f.d2 = d2;
  f.frame_all = frame_all;
  return f;
}

// A stage that removes given ids, declares given pairs, and keeps what it was shown.
class FixedStage final : public ElasticPolicy {
 public:
  FixedStage(Ids remove, std::vector<DegradedPair> degraded)
      : remove_(std::move(remove)), degraded_(std::move(degraded)) {}
  ParamSchema parameters() const override { return {}; }
  void configure(const YAML::Node&, const PluginContext&) override {}
  PolicyDecision decide(const std::vector<FactorResidual>& factors, const PolicyWindow&) override {
    seen = factors;
    return PolicyDecision{remove_, degraded_};
  }
  std::vector<FactorResidual> seen;

 private:
  Ids remove_;
  std::vector<DegradedPair> degraded_;
};

PolicyWindow window() {
  PolicyWindow w;
  w.oldest = kT0;
  w.newest = kT0 + 20 * kSecond;
  return w;
}

TEST(ChainPolicy, RemovalsAreTheUnionAndLaterStagesSeeWhatIsLeft) {
  auto first = std::make_shared<FixedStage>(Ids{2, 7}, std::vector<DegradedPair>{{'G', 3, "gnss0"}});
  auto second = std::make_shared<FixedStage>(Ids{4}, std::vector<DegradedPair>{{'G', 3, "gnss0"}, {'L', 1, "lidar0"}});
  ChainPolicy chain({{"policy.stages[0]", first}, {"policy.stages[1]", second}});
  std::vector<FactorResidual> factors;
  for (FactorId id = 1; id <= 8; ++id) factors.push_back(factor(id, 'L', "lidar0", 1, 0.1, 8));
  const PolicyDecision d = chain.decide(factors, window());
  EXPECT_EQ(d.remove, (Ids{2, 4, 7}));
  EXPECT_EQ(d.degraded, (std::vector<DegradedPair>{{'G', 3, "gnss0"}, {'L', 1, "lidar0"}}));
  // The second stage was shown the 6 factors the first left, each knowing its frame lost 2.
  ASSERT_EQ(second->seen.size(), 6u);
  for (const FactorResidual& f : second->seen) {
    EXPECT_NE(f.id, 2u);
    EXPECT_NE(f.id, 7u);
    EXPECT_EQ(f.frame_all, 8);
    EXPECT_EQ(f.frame_removed, 2);
  }
}

TEST(ChainPolicy, Chi2AfterAStageCountsThatStagesRemovalsInTheFrameRule) {
  // A stage removes 3 of cam0's 6 factors on keyframe 4; chi2 then rejects 1 of the 3 left:
  // 4 of N^all = 6 are gone (67 % > 50 %), so the frame is degraded and its last 2 go too.
  // Alone, chi2 would see 1 of 3 rejected (33 %) and keep the frame.
  auto stage = std::make_shared<FixedStage>(Ids{1, 2, 3}, std::vector<DegradedPair>{});
  auto chi2 = std::make_shared<ChiSquarePolicy>(configuredPolicy<ChiSquarePolicy>("{}"));
  ChainPolicy chain({{"policy.stages[0]", stage}, {"policy.stages[1]", chi2}});
  std::vector<FactorResidual> factors;
  for (FactorId id = 1; id <= 6; ++id) factors.push_back(factor(id, 'V', "cam0", 4, id == 4 ? 100.0 : 0.5, 6));
  const PolicyDecision d = chain.decide(factors, window());
  EXPECT_EQ(d.remove, (Ids{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(d.degraded, (std::vector<DegradedPair>{{'V', 4, "cam0"}}));
  ChiSquarePolicy alone = configuredPolicy<ChiSquarePolicy>("{}");
  const std::vector<FactorResidual> rest(factors.begin() + 3, factors.end());
  EXPECT_EQ(alone.decide(rest, window()).remove, (Ids{4}));
}

TEST(ChainPolicy, ScheduleThenChi2) {
  // The loss-and-recovery experiment's chain: GNSS off over [0, 10) s of the run, then chi2.
  auto schedule = std::make_shared<SchedulePolicy>(
      configuredPolicy<SchedulePolicy>("{intervals: [{modality: G, from_s: 0, to_s: 10}]}"));
  auto chi2 = std::make_shared<ChiSquarePolicy>(configuredPolicy<ChiSquarePolicy>("{}"));
  ChainPolicy chain({{"policy.stages[0]", schedule}, {"policy.stages[1]", chi2}});
  const std::vector<FactorResidual> factors = {
      factor(1, 'G', "gnss0", 2, 0.5),    // inside the schedule: removed by it
      factor(2, 'G', "gnss0", 12, 0.5),   // consistent, outside: kept
      factor(3, 'G', "gnss0", 14, 50.0),  // outside, an outlier: removed by chi2
      factor(4, 'I', "imu0", 2, 1e9),     // IMU: never removed
  };
  const PolicyDecision d = chain.decide(factors, window());
  EXPECT_EQ(d.remove, (Ids{1, 3}));
  std::set<KeyframeId> degraded;
  for (const DegradedPair& p : d.degraded) degraded.insert(p.keyframe);
  EXPECT_EQ(degraded, (std::set<KeyframeId>{2, 14}));
}

TEST(ChainPolicy, PassesTheConformanceKitsPolicyChecks) {
  conformance::Report report;
  conformance::checkPolicy(
      [] {
        auto schedule = std::make_shared<SchedulePolicy>(configuredPolicy<SchedulePolicy>(
            "{intervals: [{modality: V, from_s: 20, to_s: 40}, {modality: G, from_s: 50, to_s: 70}]}"));
        auto chi2 = std::make_shared<ChiSquarePolicy>(configuredPolicy<ChiSquarePolicy>("{}"));
        return std::make_shared<ChainPolicy>(std::vector<ChainPolicy::Stage>{
            {"policy.stages[0]", schedule}, {"policy.stages[1]", chi2}});
      },
      conformance::PolicyCheckOptions{}, report);
  EXPECT_EQ(report.count(conformance::Outcome::kFail), 0u);
  EXPECT_GE(report.count(conformance::Outcome::kPass), 8u);
  for (const auto& r : report.results()) {
    EXPECT_NE(r.outcome, conformance::Outcome::kFail) << r.name << ": " << r.message;
  }
}

TEST(ChainPolicy, RefusesAnEmptyChain) {
  EXPECT_THROW(ChainPolicy(std::vector<ChainPolicy::Stage>{}), std::invalid_argument);
  EXPECT_THROW(ChainPolicy({{"policy.stages[0]", nullptr}}), std::invalid_argument);
}

}  // namespace
}  // namespace vilog::kernel
