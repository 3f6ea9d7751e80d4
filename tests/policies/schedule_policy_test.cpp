// The schedule policy: modalities disabled over [from, to), both time references, interval
// boundaries to the nanosecond, I and P refused, determinism, and parameter errors with their
// key paths.
#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "policy_test_util.h"
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "policy_schedule/schedule_policy.h"
#include "vilog/errors.h"
#include "vilog/parameters.h"

namespace vilog::policies {
namespace {

constexpr Timestamp kSecond = 1'000'000'000LL;
// The oldest stamp of the first window: 1000 s on the data clock.
constexpr Timestamp kT0 = 1000 * kSecond;

FactorResidual factor(FactorId id, Modality m, KeyframeId kf, Timestamp stamp) {
  FactorResidual f;
  f.id = id;
  f.modality = m;
  f.keyframe = kf;
  f.stamp = stamp;
  f.dim = 2;
  f.d2 = 0.1;  // consistent: the schedule ignores residuals
  return f;
}

PolicyWindow window(std::int64_t index, Timestamp oldest) {
  PolicyWindow w;
  w.index = index;
  w.oldest = oldest;
  w.newest = oldest + 10 * kSecond;
  return w;
}

using testing::context;
using testing::Ids;
using testing::pairs;

SchedulePolicy configured(const std::string& yaml) { return testing::configuredPolicy<SchedulePolicy>(yaml); }
std::string configErrorPath(const std::string& yaml) {
  return testing::configErrorPathOf<SchedulePolicy>(yaml);
}

// G factors around the boundaries of [10 s, 20 s) after kT0, V and I factors inside it.
std::vector<FactorResidual> boundaryFactors() {
  return {
      factor(1, 'G', 1, kT0 + 10 * kSecond - 1),  // 1 ns before from: kept
      factor(2, 'G', 2, kT0 + 10 * kSecond),      // at from: removed
      factor(3, 'G', 3, kT0 + 15 * kSecond),      // inside: removed
      factor(4, 'G', 4, kT0 + 20 * kSecond - 1),  // 1 ns before to: removed
      factor(5, 'G', 5, kT0 + 20 * kSecond),      // at to: kept
      factor(6, 'V', 3, kT0 + 15 * kSecond),      // another modality: kept
      factor(7, 'I', 3, kT0 + 15 * kSecond),      // IMU: kept
      factor(8, 'P', 3, kT0 + 15 * kSecond),      // prior: kept
      factor(9, 'G', 3, kT0 + 15 * kSecond),      // a second fix on keyframe 3: removed
  };
}

TEST(SchedulePolicy, StartReferenceRemovesFactorsInsideTheHalfOpenInterval) {
  SchedulePolicy policy = configured("{intervals: [{modality: G, from_s: 10, to_s: 20.0}]}");
  EXPECT_EQ(policy.timeReference(), SchedulePolicy::TimeReference::kStart);
  const PolicyDecision d = policy.decide(boundaryFactors(), window(0, kT0));
  EXPECT_EQ(d.remove, (Ids{2, 3, 4, 9}));
  EXPECT_EQ(d.degraded, pairs({{'G', 2}, {'G', 3}, {'G', 4}}));
  ASSERT_TRUE(policy.origin());
  EXPECT_EQ(*policy.origin(), kT0);
}

TEST(SchedulePolicy, StartReferenceKeepsTheFirstWindowsOrigin) {
  SchedulePolicy policy = configured("{intervals: [{modality: G, from_s: 10, to_s: 20}]}");
  EXPECT_TRUE(policy.decide({}, window(0, kT0)).remove.empty());
  // A later window starts 5 s after the first: the interval is still [kT0 + 10, kT0 + 20).
  const std::vector<FactorResidual> factors = {
      factor(1, 'G', 10, kT0 + 12 * kSecond),  // inside
      factor(2, 'G', 11, kT0 + 22 * kSecond),  // would be inside, measured from the new oldest
  };
  const PolicyDecision d = policy.decide(factors, window(5, kT0 + 5 * kSecond));
  EXPECT_EQ(d.remove, (Ids{1}));
  EXPECT_EQ(d.degraded, pairs({{'G', 10}}));
  // Reconfiguring forgets the origin.
  policy.configure(YAML::Load("{intervals: [{modality: G, from_s: 10, to_s: 20}]}"), context());
  EXPECT_FALSE(policy.origin());
  EXPECT_EQ(policy.decide(factors, window(6, kT0 + 5 * kSecond)).remove, (Ids{2}));
}

TEST(SchedulePolicy, AbsoluteReferenceReadsTheDataClock) {
  SchedulePolicy policy = configured(
      "{time_reference: absolute, intervals: [{modality: G, from_s: 1010, to_s: 1020}]}");
  EXPECT_EQ(policy.timeReference(), SchedulePolicy::TimeReference::kAbsolute);
  // The window's oldest stamp plays no part.
  for (Timestamp oldest : {kT0, kT0 + 7 * kSecond, Timestamp{0}}) {
    const PolicyDecision d = policy.decide(boundaryFactors(), window(0, oldest));
    EXPECT_EQ(d.remove, (Ids{2, 3, 4, 9}));
    EXPECT_EQ(d.degraded, pairs({{'G', 2}, {'G', 3}, {'G', 4}}));
  }
}

TEST(SchedulePolicy, AbsoluteBoundsAreExactToTheNanosecondAtEpochMagnitudes) {
  // 1403715523.912 s cannot be held exactly by a double; the bound must still be exact.
  SchedulePolicy policy = configured(
      "{time_reference: absolute, intervals: [{modality: L, from_s: 1403715523.912, "
      "to_s: 1403715524.000000001}]}");
  const Timestamp from = 1403715523912000000LL;
  const Timestamp to = 1403715524000000001LL;
  const std::vector<FactorResidual> factors = {
      factor(1, 'L', 1, from - 1), factor(2, 'L', 2, from), factor(3, 'L', 3, to - 1),
      factor(4, 'L', 4, to)};
  const PolicyDecision d = policy.decide(factors, window(0, from - kSecond));
  EXPECT_EQ(d.remove, (Ids{2, 3}));
  EXPECT_EQ(d.degraded, pairs({{'L', 2}, {'L', 3}}));
}

TEST(SchedulePolicy, SeveralIntervalsAndModalities) {
  SchedulePolicy policy = configured(
      "{intervals: [{modality: G, from_s: 0, to_s: 2}, {modality: V, from_s: 1, to_s: 3},"
      " {modality: G, from_s: 4, to_s: .inf}, {modality: W, from_s: -.inf, to_s: 0.5}]}");
  ASSERT_EQ(policy.intervals().size(), 4u);
  EXPECT_EQ(policy.intervals()[1].modality, 'V');
  EXPECT_DOUBLE_EQ(policy.intervals()[1].from_s, 1.0);
  EXPECT_DOUBLE_EQ(policy.intervals()[1].to_s, 3.0);
  std::vector<FactorResidual> factors;
  FactorId id = 1;
  // One G, V and W factor a keyframe, a keyframe every 0.5 s from kT0 to kT0 + 5 s.
  for (KeyframeId kf = 0; kf <= 10; ++kf) {
    for (Modality m : {'G', 'V', 'W', 'I'}) factors.push_back(factor(id++, m, kf, kT0 + kf * kSecond / 2));
  }
  const PolicyDecision d = policy.decide(factors, window(0, kT0));
  // Expected: G at t in [0, 2) or >= 4 (kf 0..3, 8..10), V at t in [1, 3) (kf 2..5), W at t < 0.5
  // (kf 0); ids are 4 kf + {1 G, 2 V, 3 W}.
  Ids expected;
  std::vector<DegradedPair> expected_degraded;
  for (KeyframeId kf = 0; kf <= 10; ++kf) {
    const FactorId base = static_cast<FactorId>(4 * kf);
    if (kf <= 3 || kf >= 8) expected.push_back(base + 1);
    if (kf >= 2 && kf <= 5) expected.push_back(base + 2);
    if (kf == 0) expected.push_back(base + 3);
  }
  std::sort(expected.begin(), expected.end());
  for (KeyframeId kf : {0, 1, 2, 3, 8, 9, 10}) expected_degraded.push_back({'G', kf});
  for (KeyframeId kf : {2, 3, 4, 5}) expected_degraded.push_back({'V', kf});
  expected_degraded.push_back({'W', 0});
  EXPECT_EQ(d.remove, expected);
  EXPECT_EQ(d.degraded, expected_degraded);
}

TEST(SchedulePolicy, DecisionDoesNotDependOnInputOrder) {
  SchedulePolicy policy = configured(
      "{intervals: [{modality: G, from_s: 10, to_s: 20}, {modality: V, from_s: 14, to_s: 16}]}");
  std::vector<FactorResidual> factors = boundaryFactors();
  const PolicyDecision first = policy.decide(factors, window(0, kT0));
  EXPECT_EQ(first.remove, (Ids{2, 3, 4, 6, 9}));
  EXPECT_EQ(first.degraded, pairs({{'G', 2}, {'G', 3}, {'G', 4}, {'V', 3}}));
  std::mt19937 rng(7);
  for (int round = 0; round < 5; ++round) {
    std::shuffle(factors.begin(), factors.end(), rng);
    const PolicyDecision again = policy.decide(factors, window(round + 1, kT0 + kSecond));
    EXPECT_EQ(again.remove, first.remove);
    EXPECT_EQ(again.degraded, first.degraded);
  }
}

TEST(SchedulePolicy, NoIntervalsRemovesNothing) {
  for (const char* yaml : {"{}", "~", "{intervals: []}", "{time_reference: absolute}"}) {
    SchedulePolicy policy = configured(yaml);
    EXPECT_TRUE(policy.intervals().empty());
    const PolicyDecision d = policy.decide(boundaryFactors(), window(0, kT0));
    EXPECT_TRUE(d.remove.empty()) << yaml;
    EXPECT_TRUE(d.degraded.empty()) << yaml;
  }
}

TEST(SchedulePolicy, BadParametersThrowConfigErrorWithKeyPath) {
  const std::string good = "{modality: G, from_s: 1, to_s: 2}";
  EXPECT_EQ(configErrorPath("{intervals: [" + good + ", {modality: G, from_s: 5, to_s: 3}]}"),
            "policy.intervals[1].to_s");
  EXPECT_EQ(configErrorPath("{intervals: [{modality: G, from_s: 5, to_s: 5}]}"),
            "policy.intervals[0].to_s");
  EXPECT_EQ(configErrorPath("{intervals: [{modality: I, from_s: 1, to_s: 2}]}"),
            "policy.intervals[0].modality");
  EXPECT_EQ(configErrorPath("{intervals: [" + good + ", " + good +
                            ", {modality: P, from_s: 1, to_s: 2}]}"),
            "policy.intervals[2].modality");
  EXPECT_EQ(configErrorPath("{intervals: [{modality: GV, from_s: 1, to_s: 2}]}"),
            "policy.intervals[0].modality");
  EXPECT_EQ(configErrorPath("{intervals: [{modality: '7', from_s: 1, to_s: 2}]}"),
            "policy.intervals[0].modality");
  EXPECT_EQ(configErrorPath("{intervals: [{from_s: 1, to_s: 2}]}"),
            "policy.intervals[0].modality");
  EXPECT_EQ(configErrorPath("{intervals: [{modality: G, to_s: 2}]}"),
            "policy.intervals[0].from_s");
  EXPECT_EQ(configErrorPath("{intervals: [{modality: G, from_s: 1}]}"),
            "policy.intervals[0].to_s");
  EXPECT_EQ(configErrorPath("{intervals: [{modality: G, from_s: .nan, to_s: 2}]}"),
            "policy.intervals[0].from_s");
  EXPECT_EQ(configErrorPath("{intervals: [{modality: G, from_s: soon, to_s: 2}]}"),
            "policy.intervals[0].from_s");
  EXPECT_EQ(configErrorPath("{intervals: [" + good + ", 3]}"), "policy.intervals[1]");
  EXPECT_EQ(configErrorPath("{intervals: " + good + "}"), "policy.intervals");
  EXPECT_EQ(configErrorPath("{time_reference: relative}"), "policy.time_reference");
  EXPECT_EQ(configErrorPath("{intervals: [" + good + "], time_reference: absolute}"), "");
}

TEST(SchedulePolicy, SchemaDeclaresTheParametersWithTheirDefaults) {
  const SchedulePolicy policy;
  const ParamSchema schema = policy.parameters();
  ASSERT_EQ(schema.size(), 2u);
  EXPECT_EQ(schema[0].name(), "intervals");
  EXPECT_EQ(schema[0].type(), ParamType::kList);
  ASSERT_EQ(schema[0].children().size(), 1u);
  const ParamSpec& item = schema[0].children()[0];
  EXPECT_EQ(item.type(), ParamType::kMap);
  ASSERT_EQ(item.children().size(), 3u);
  EXPECT_EQ(item.children()[0].name(), "modality");
  EXPECT_EQ(item.children()[1].name(), "from_s");
  EXPECT_EQ(item.children()[2].name(), "to_s");
  EXPECT_EQ(schema[1].name(), "time_reference");
  EXPECT_EQ(schema[1].choices(), (std::vector<std::string>{"start", "absolute"}));
  ASSERT_TRUE(schema[1].defaultYaml());
  EXPECT_EQ(*schema[1].defaultYaml(), "start");
  EXPECT_NO_THROW(configured(policy.exampleParameters()));
}

TEST(SchedulePolicy, ValidatedParametersConfigureThePolicy) {
  SchedulePolicy policy;
  const YAML::Node validated = validateParameters(
      YAML::Load("{intervals: [{modality: G, from_s: 10, to_s: 20}]}"), policy.parameters(),
      "policy");
  policy.configure(validated, context());
  EXPECT_EQ(policy.timeReference(), SchedulePolicy::TimeReference::kStart);
  EXPECT_EQ(policy.decide(boundaryFactors(), window(0, kT0)).remove, (Ids{2, 3, 4, 9}));
  try {
    validateParameters(YAML::Load("{intervals: [{modality: G, from_s: 10}]}"),
                       policy.parameters(), "policy");
    ADD_FAILURE() << "an interval without to_s passed validation";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.keyPath(), "policy.intervals[0].to_s");
  }
}

}  // namespace
}  // namespace vilog::policies
