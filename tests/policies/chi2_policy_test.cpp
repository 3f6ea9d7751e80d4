// The chi2 culling policy: thresholds against published χ² tables and closed forms, the per-
// factor test at the threshold, the frame rule at and above the ratio, GNSS one by one, I and P
// never touched, determinism, and parameter errors with their key paths. Every expected
// verdict is computed here from table values, never from the policy's own threshold().
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "policy_test_util.h"
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "policy_chi2/chi2_policy.h"
#include "vilog/errors.h"
#include "vilog/parameters.h"

namespace vilog::policies {
namespace {

// χ² quantiles at p = 0.99 for 1, 2, 3 degrees of freedom, as printed in the usual tables
// (e.g. NIST/SEMATECH e-Handbook, table 1.3.6.7.4), three decimals.
constexpr double kTable099[] = {0.0, 6.635, 9.210, 11.345};
// The same at p = 0.95.
constexpr double kTable095[] = {0.0, 3.841, 5.991, 7.815};

// For 2 degrees of freedom the χ² CDF is 1 − exp(−x / 2), so the quantile is −2 ln(1 − p).
double closedFormDof2(double p) { return -2.0 * std::log(1.0 - p); }

FactorResidual factor(FactorId id, Modality m, KeyframeId kf, int dim, double d2) {
  FactorResidual f;
  f.id = id;
  f.modality = m;
  f.keyframe = kf;
  f.stamp = 1'000'000'000LL * kf;
  f.dim = dim;
  f.d2 = d2;
  return f;
}

using testing::context;
using testing::Ids;
using testing::pairs;

ChiSquarePolicy configured(const std::string& yaml) { return testing::configuredPolicy<ChiSquarePolicy>(yaml); }
std::string configErrorPath(const std::string& yaml) {
  return testing::configErrorPathOf<ChiSquarePolicy>(yaml);
}

TEST(ChiSquarePolicy, QuantilesMatchPublishedTable) {
  ChiSquarePolicy policy = configured("{confidence: 0.99}");
  for (int dof = 1; dof <= 3; ++dof) {
    EXPECT_NEAR(policy.threshold(dof), kTable099[dof], 1e-3) << "dof " << dof;
  }
}

TEST(ChiSquarePolicy, QuantileOfTwoDofMatchesClosedForm) {
  for (double p : {0.5, 0.9, 0.95, 0.99, 0.999, 0.999999}) {
    ChiSquarePolicy policy = configured("{confidence: " + std::to_string(p) + "}");
    const double expected = closedFormDof2(p);
    EXPECT_NEAR(policy.threshold(2), expected, 1e-9 * expected) << "p " << p;
  }
}

TEST(ChiSquarePolicy, ThresholdRejectsNonPositiveDimension) {
  ChiSquarePolicy policy;
  EXPECT_THROW(policy.threshold(0), std::invalid_argument);
  EXPECT_THROW(policy.threshold(-3), std::invalid_argument);
}

TEST(ChiSquarePolicy, FactorJustBelowThresholdKeptJustAboveRejected) {
  ChiSquarePolicy policy = configured("{}");
  const double t2 = closedFormDof2(0.99);  // 9.2103403720
  // GNSS, one factor per keyframe: a rejected fix also degrades G there.
  const std::vector<FactorResidual> factors = {
      factor(1, 'G', 1, 2, t2 * (1.0 - 1e-9)),
      factor(2, 'G', 2, 2, t2 * (1.0 + 1e-9)),
      factor(3, 'G', 3, 3, kTable099[3] - 2e-3),  // the exact value is 11.3449
      factor(4, 'G', 4, 3, kTable099[3] + 2e-3),
      factor(5, 'G', 5, 1, kTable099[1] - 2e-3),  // 6.6349
      factor(6, 'G', 6, 1, kTable099[1] + 2e-3),
  };
  const PolicyDecision d = policy.decide(factors, {});
  EXPECT_EQ(d.remove, (Ids{2, 4, 6}));
  EXPECT_EQ(d.degraded, pairs({{'G', 2}, {'G', 4}, {'G', 6}}));
}

TEST(ChiSquarePolicy, ExactlyHalfOfAFrameRejectedKeepsTheFrame) {
  ChiSquarePolicy policy = configured("{}");
  const double reject = 2.0 * kTable099[2];
  const double keep = 0.5 * kTable099[2];
  const std::vector<FactorResidual> factors = {
      factor(10, 'V', 5, 2, reject), factor(11, 'V', 5, 2, keep),
      factor(12, 'V', 5, 2, reject), factor(13, 'V', 5, 2, keep),
      // LiDAR (dim 1), 1 of 2 rejected: also exactly 50 %.
      factor(20, 'L', 5, 1, 2.0 * kTable099[1]), factor(21, 'L', 5, 1, 0.1),
  };
  const PolicyDecision d = policy.decide(factors, {});
  EXPECT_EQ(d.remove, (Ids{10, 12, 20}));
  EXPECT_TRUE(d.degraded.empty());
}

TEST(ChiSquarePolicy, MoreThanHalfOfAFrameRejectedRemovesTheFrame) {
  ChiSquarePolicy policy = configured("{}");
  const double reject = 2.0 * kTable099[2];
  const double keep = 0.5 * kTable099[2];
  std::vector<FactorResidual> factors;
  // Keyframe 7: 4 of 7 visual factors rejected (57 %): all 7 go, (V, 7) degraded.
  for (FactorId id = 100; id < 107; ++id) factors.push_back(factor(id, 'V', 7, 2, id < 104 ? reject : keep));
  // Keyframe 8: 1 of 4 rejected: only that one goes.
  for (FactorId id = 200; id < 204; ++id) factors.push_back(factor(id, 'V', 8, 2, id == 201 ? reject : keep));
  // Keyframe 7 LiDAR: 2 of 3 rejected (dim 1): all 3 go, (L, 7) degraded.
  factors.push_back(factor(300, 'L', 7, 1, 7.0));
  factors.push_back(factor(301, 'L', 7, 1, 100.0));
  factors.push_back(factor(302, 'L', 7, 1, 1.0));
  // Keyframe 7 GNSS, consistent: untouched by the visual frame's fate.
  factors.push_back(factor(400, 'G', 7, 3, 1.0));
  const PolicyDecision d = policy.decide(factors, {});
  EXPECT_EQ(d.remove, (Ids{100, 101, 102, 103, 104, 105, 106, 201, 300, 301, 302}));
  EXPECT_EQ(d.degraded, pairs({{'L', 7}, {'V', 7}}));
}

TEST(ChiSquarePolicy, GnssFactorsAreRejectedOneByOne) {
  ChiSquarePolicy policy = configured("{}");
  const double reject = 3.0 * kTable099[3];
  const double keep = 0.3 * kTable099[3];
  const std::vector<FactorResidual> factors = {
      // One fix a keyframe: rejected fixes go alone and degrade G there.
      factor(1, 'G', 1, 3, keep), factor(2, 'G', 2, 3, reject), factor(3, 'G', 3, 3, keep),
      factor(4, 'G', 4, 3, reject),
      // Three fixes on keyframe 5, two rejected (67 %): only those two go (no frame rule), G is
      // degraded at 5.
      factor(5, 'G', 5, 3, reject), factor(6, 'G', 5, 3, keep), factor(7, 'G', 5, 3, reject),
      // Two fixes on keyframe 6, one rejected (exactly 50 %): it goes, no degraded pair.
      factor(8, 'G', 6, 3, reject), factor(9, 'G', 6, 3, keep),
  };
  const PolicyDecision d = policy.decide(factors, {});
  EXPECT_EQ(d.remove, (Ids{2, 4, 5, 7, 8}));
  EXPECT_EQ(d.degraded, pairs({{'G', 2}, {'G', 4}, {'G', 5}}));
}

TEST(ChiSquarePolicy, PluginDefinedLettersAreJudgedFactorByFactor) {
  ChiSquarePolicy policy = configured("{}");
  // 'W' (say, wheel odometry): 3 of 4 rejected on keyframe 2: the fourth stays.
  const std::vector<FactorResidual> factors = {
      factor(1, 'W', 2, 1, 50.0), factor(2, 'W', 2, 1, 50.0), factor(3, 'W', 2, 1, 50.0),
      factor(4, 'W', 2, 1, 0.5)};
  const PolicyDecision d = policy.decide(factors, {});
  EXPECT_EQ(d.remove, (Ids{1, 2, 3}));
  EXPECT_EQ(d.degraded, pairs({{'W', 2}}));
}

TEST(ChiSquarePolicy, ImuAndPriorFactorsAreNeverRemovedNorCounted) {
  // Ratio 0: any rejection drops a frame modality's whole frame; I and P must still stay.
  ChiSquarePolicy policy = configured("{frame_reject_ratio: 0.0}");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<FactorResidual> imu_and_prior = {
      factor(1, 'I', 3, 15, 1e12), factor(2, 'I', 4, 15, nan), factor(3, 'P', 3, 30, inf),
      factor(4, 'P', kNoKeyframe, 6, 1e9), factor(5, 'I', 3, 0, 1e6)};
  PolicyDecision d = policy.decide(imu_and_prior, {});
  EXPECT_TRUE(d.remove.empty());
  EXPECT_TRUE(d.degraded.empty());

  // At the default ratio, 1 of 2 visual factors rejected on keyframe 3 is 50 %: kept. Were the
  // IMU and prior factors of keyframe 3 counted, the share would change; the frame must stay.
  policy = configured("{}");
  std::vector<FactorResidual> factors = imu_and_prior;
  factors.push_back(factor(10, 'V', 3, 2, 100.0));
  factors.push_back(factor(11, 'V', 3, 2, 1.0));
  d = policy.decide(factors, {});
  EXPECT_EQ(d.remove, (Ids{10}));
  EXPECT_TRUE(d.degraded.empty());
}

TEST(ChiSquarePolicy, NanResidualIsRejected) {
  ChiSquarePolicy policy = configured("{}");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<FactorResidual> factors = {
      // Keyframe 1: one NaN of 4 visual factors: it alone goes.
      factor(1, 'V', 1, 2, nan), factor(2, 'V', 1, 2, 1.0), factor(3, 'V', 1, 2, 1.0),
      factor(4, 'V', 1, 2, 1.0),
      // Keyframe 2: 3 NaN of 4: the frame goes.
      factor(5, 'V', 2, 2, nan), factor(6, 'V', 2, 2, nan), factor(7, 'V', 2, 2, nan),
      factor(8, 'V', 2, 2, 1.0),
      // GNSS NaN: rejected.
      factor(9, 'G', 3, 3, nan)};
  const PolicyDecision d = policy.decide(factors, {});
  EXPECT_EQ(d.remove, (Ids{1, 5, 6, 7, 8, 9}));
  EXPECT_EQ(d.degraded, pairs({{'G', 3}, {'V', 2}}));
}

TEST(ChiSquarePolicy, EmptyWindowGivesEmptyDecision) {
  ChiSquarePolicy policy;
  const PolicyDecision d = policy.decide({}, {});
  EXPECT_TRUE(d.remove.empty());
  EXPECT_TRUE(d.degraded.empty());
}

// A window of 20 keyframes with V, L, G, I and P factors whose D is drawn either well below
// (≤ 0.8×) or well above (≥ 1.25×) the tabulated threshold, so every verdict is known by
// construction; the expected decision is derived from those draws.
struct DrawnWindow {
  std::vector<FactorResidual> factors;
  PolicyDecision expected;
};

DrawnWindow drawWindow(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> below(0.0, 0.8);
  std::uniform_real_distribution<double> above(1.25, 20.0);
  std::bernoulli_distribution outlier(0.3);
  std::uniform_int_distribution<int> count(1, 12);
  DrawnWindow w;
  FactorId next = 1000;
  for (KeyframeId kf = 0; kf < 20; ++kf) {
    w.factors.push_back(factor(next++, 'I', kf, 15, 1e9 * above(rng)));
    if (kf == 0) w.factors.push_back(factor(next++, 'P', kf, 15, 1e9));
    for (Modality m : {'V', 'L', 'G'}) {
      const int dim = m == 'V' ? 2 : (m == 'L' ? 1 : 3);
      const int n = m == 'G' ? 1 : count(rng);
      std::vector<FactorId> all, rejected;
      for (int i = 0; i < n; ++i) {
        const bool bad = outlier(rng);
        const double d2 = kTable099[dim] * (bad ? above(rng) : below(rng));
        w.factors.push_back(factor(next, m, kf, dim, d2));
        all.push_back(next);
        if (bad) rejected.push_back(next);
        ++next;
      }
      const bool degraded = 2 * rejected.size() > all.size();  // more than 50 %
      const std::vector<FactorId>& gone = (degraded && m != 'G') ? all : rejected;
      w.expected.remove.insert(w.expected.remove.end(), gone.begin(), gone.end());
      if (degraded) w.expected.degraded.push_back({m, kf});
    }
  }
  std::sort(w.expected.remove.begin(), w.expected.remove.end());
  std::sort(w.expected.degraded.begin(), w.expected.degraded.end(),
            [](const DegradedPair& a, const DegradedPair& b) {
              return a.modality != b.modality ? a.modality < b.modality : a.keyframe < b.keyframe;
            });
  return w;
}

TEST(ChiSquarePolicy, DecisionMatchesDrawnVerdictsWhateverTheInputOrder) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    DrawnWindow w = drawWindow(seed);
    ChiSquarePolicy policy = configured("{}");
    const PolicyDecision first = policy.decide(w.factors, {});
    EXPECT_EQ(first.remove, w.expected.remove) << "seed " << seed;
    EXPECT_EQ(first.degraded, w.expected.degraded) << "seed " << seed;
    EXPECT_FALSE(first.remove.empty());
    EXPECT_FALSE(first.degraded.empty());

    std::mt19937 shuffler(seed + 100);
    for (int round = 0; round < 5; ++round) {
      std::shuffle(w.factors.begin(), w.factors.end(), shuffler);
      ChiSquarePolicy fresh = configured("{}");
      for (ChiSquarePolicy* p : {&policy, &fresh}) {
        const PolicyDecision again = p->decide(w.factors, {});
        EXPECT_EQ(again.remove, first.remove);
        EXPECT_EQ(again.degraded, first.degraded);
      }
    }
  }
}

TEST(ChiSquarePolicy, ConfidenceFromConfigChangesThresholds) {
  ChiSquarePolicy policy = configured("{confidence: 0.95}");
  for (int dof = 1; dof <= 3; ++dof) {
    EXPECT_NEAR(policy.threshold(dof), kTable095[dof], 1e-3) << "dof " << dof;
  }
  // D = 7 in 2 dof: above χ²(0.95, 2) = 5.991, below χ²(0.99, 2) = 9.210.
  const std::vector<FactorResidual> factors = {factor(1, 'G', 1, 2, 7.0)};
  EXPECT_EQ(policy.decide(factors, {}).remove, (Ids{1}));
  // Re-configuring forgets the cached thresholds.
  policy.configure(YAML::Load("{confidence: 0.99}"), context());
  EXPECT_NEAR(policy.threshold(2), kTable099[2], 1e-3);
  EXPECT_TRUE(policy.decide(factors, {}).remove.empty());
}

TEST(ChiSquarePolicy, RejectRatioFromConfig) {
  const double reject = 2.0 * kTable099[2];
  const std::vector<FactorResidual> factors = {
      factor(1, 'V', 1, 2, reject), factor(2, 'V', 1, 2, 1.0), factor(3, 'V', 1, 2, 1.0),
      factor(4, 'V', 1, 2, 1.0)};
  // 1 of 4 = 25 %: more than 0.2, not more than 0.25.
  EXPECT_EQ(configured("{frame_reject_ratio: 0.2}").decide(factors, {}).remove, (Ids{1, 2, 3, 4}));
  EXPECT_EQ(configured("{frame_reject_ratio: 0.25}").decide(factors, {}).remove, (Ids{1}));
  // Ratio 1: never a whole frame, even when every factor was rejected (they go one by one).
  std::vector<FactorResidual> all_bad = factors;
  for (auto& f : all_bad) f.d2 = reject;
  const PolicyDecision d = configured("{frame_reject_ratio: 1}").decide(all_bad, {});
  EXPECT_EQ(d.remove, (Ids{1, 2, 3, 4}));
  EXPECT_TRUE(d.degraded.empty());
}

TEST(ChiSquarePolicy, FrameModalitiesFromConfig) {
  // Only V frame by frame: a LiDAR frame with 3 of 4 rejected keeps its fourth factor.
  ChiSquarePolicy policy = configured("{frame_modalities: [V]}");
  const std::vector<FactorResidual> factors = {
      factor(1, 'L', 1, 1, 50.0), factor(2, 'L', 1, 1, 50.0), factor(3, 'L', 1, 1, 50.0),
      factor(4, 'L', 1, 1, 0.5)};
  PolicyDecision d = policy.decide(factors, {});
  EXPECT_EQ(d.remove, (Ids{1, 2, 3}));
  EXPECT_EQ(d.degraded, pairs({{'L', 1}}));
  // With L frame by frame (the default), the whole frame goes.
  d = configured("{}").decide(factors, {});
  EXPECT_EQ(d.remove, (Ids{1, 2, 3, 4}));
  EXPECT_EQ(d.degraded, pairs({{'L', 1}}));
}

TEST(ChiSquarePolicy, AbsentKeysTakeTheDeclaredDefaults) {
  for (const char* yaml : {"{}", "~"}) {
    const ChiSquarePolicy policy = configured(yaml);
    EXPECT_DOUBLE_EQ(policy.options().confidence, 0.99);
    EXPECT_DOUBLE_EQ(policy.options().frame_reject_ratio, 0.5);
    EXPECT_EQ(policy.options().frame_modalities, "VL");
  }
  const ChiSquarePolicy policy =
      configured("{confidence: 0.9, frame_reject_ratio: 0.3, frame_modalities: [L, W]}");
  EXPECT_DOUBLE_EQ(policy.options().confidence, 0.9);
  EXPECT_DOUBLE_EQ(policy.options().frame_reject_ratio, 0.3);
  EXPECT_EQ(policy.options().frame_modalities, "LW");
}

TEST(ChiSquarePolicy, BadParametersThrowConfigErrorWithKeyPath) {
  EXPECT_EQ(configErrorPath("{frame_reject_ratio: 1.5}"), "policy.frame_reject_ratio");
  EXPECT_EQ(configErrorPath("{frame_reject_ratio: -0.1}"), "policy.frame_reject_ratio");
  EXPECT_EQ(configErrorPath("{frame_reject_ratio: half}"), "policy.frame_reject_ratio");
  EXPECT_EQ(configErrorPath("{confidence: 1.0}"), "policy.confidence");
  EXPECT_EQ(configErrorPath("{confidence: 0}"), "policy.confidence");
  EXPECT_EQ(configErrorPath("{confidence: -0.5}"), "policy.confidence");
  EXPECT_EQ(configErrorPath("{confidence: .nan}"), "policy.confidence");
  EXPECT_EQ(configErrorPath("{confidence: [0.99]}"), "policy.confidence");
  EXPECT_EQ(configErrorPath("{frame_modalities: V}"), "policy.frame_modalities");
  EXPECT_EQ(configErrorPath("{frame_modalities: [V, I]}"), "policy.frame_modalities[1]");
  EXPECT_EQ(configErrorPath("{frame_modalities: [P]}"), "policy.frame_modalities[0]");
  EXPECT_EQ(configErrorPath("{frame_modalities: [VL]}"), "policy.frame_modalities[0]");
  EXPECT_EQ(configErrorPath("{frame_modalities: [V, L, V]}"), "policy.frame_modalities[2]");
  EXPECT_EQ(configErrorPath("[1, 2]"), "policy");
  // Good values at the edges of the ranges.
  EXPECT_EQ(configErrorPath("{frame_reject_ratio: 0, confidence: 0.000001}"), "");
  EXPECT_EQ(configErrorPath("{frame_reject_ratio: 1, confidence: 0.999999, frame_modalities: []}"),
            "");
}

TEST(ChiSquarePolicy, OptionsConstructorValidates) {
  ChiSquarePolicy::Options options;
  options.confidence = 1.0;
  EXPECT_THROW(ChiSquarePolicy{options}, ConfigError);
  options = {};
  options.frame_modalities = "VI";
  EXPECT_THROW(ChiSquarePolicy{options}, ConfigError);
  options = {};
  options.confidence = 0.95;
  EXPECT_NEAR(ChiSquarePolicy(options).threshold(2), kTable095[2], 1e-3);
}

TEST(ChiSquarePolicy, SchemaDeclaresTheParametersWithTheirDefaults) {
  const ChiSquarePolicy policy;
  const ParamSchema schema = policy.parameters();
  ASSERT_EQ(schema.size(), 3u);
  EXPECT_EQ(schema[0].name(), "confidence");
  EXPECT_EQ(schema[0].type(), ParamType::kDouble);
  ASSERT_TRUE(schema[0].defaultYaml());
  EXPECT_DOUBLE_EQ(YAML::Load(*schema[0].defaultYaml()).as<double>(), 0.99);
  EXPECT_EQ(schema[1].name(), "frame_reject_ratio");
  EXPECT_EQ(schema[1].type(), ParamType::kDouble);
  ASSERT_TRUE(schema[1].defaultYaml());
  EXPECT_DOUBLE_EQ(YAML::Load(*schema[1].defaultYaml()).as<double>(), 0.5);
  EXPECT_EQ(schema[2].name(), "frame_modalities");
  EXPECT_EQ(schema[2].type(), ParamType::kStringList);
  ASSERT_TRUE(schema[2].defaultYaml());
  EXPECT_EQ(YAML::Load(*schema[2].defaultYaml()).as<std::vector<std::string>>(),
            (std::vector<std::string>{"V", "L"}));
  // The example parameters configure the policy.
  EXPECT_NO_THROW(configured(policy.exampleParameters()));
}

TEST(ChiSquarePolicy, ValidatedDefaultsConfigureThePolicy) {
  // Through the SDK's validation, as the kernel does it.
  ChiSquarePolicy policy;
  const YAML::Node validated = validateParameters(YAML::Load("{}"), policy.parameters(), "policy");
  policy.configure(validated, context());
  EXPECT_DOUBLE_EQ(policy.options().confidence, 0.99);
  EXPECT_DOUBLE_EQ(policy.options().frame_reject_ratio, 0.5);
  EXPECT_EQ(policy.options().frame_modalities, "VL");
  try {
    validateParameters(YAML::Load("{frame_reject_ratio: 1.5}"), policy.parameters(), "policy");
    ADD_FAILURE() << "ratio 1.5 passed validation";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.keyPath(), "policy.frame_reject_ratio");
  }
}

}  // namespace
}  // namespace vilog::policies

// Algorithm 1's > 50 % rule counts N^all, the factors culled in earlier windows included: the
// kernel passes each frame's tallies (frame_all, frame_removed) with its factors.
namespace vilog::policies {
namespace {

FactorResidual frameFactor(FactorId id, const std::string& sensor, KeyframeId kf, double d2,
                           int frame_all, int frame_removed) {
  FactorResidual f = factor(id, 'V', kf, 2, d2);
  f.sensor = sensor;
  f.frame_all = frame_all;
  f.frame_removed = frame_removed;
  return f;
}

TEST(ChiSquarePolicyFrames, AFrameThatLost40PercentAndThenAThirdOfTheRestIsDegraded) {
  ChiSquarePolicy policy = configured("{}");
  const double reject = 2.0 * kTable099[2];
  const double keep = 0.5 * kTable099[2];
  // Window 1: 10 factors, 4 rejected (40 %): those 4 go, the frame stays.
  std::vector<FactorResidual> first;
  for (FactorId id = 1; id <= 10; ++id) first.push_back(frameFactor(id, "cam0", 3, id <= 4 ? reject : keep, 10, 0));
  PolicyDecision d = policy.decide(first, {});
  EXPECT_EQ(d.remove, (Ids{1, 2, 3, 4}));
  EXPECT_TRUE(d.degraded.empty());
  // Window 2: the 6 survivors, 2 of them rejected: 6 of N^all = 10 removed (60 %): all go and
  // (V, 3, cam0) is degraded, although 2 of 6 is only a third of what the window shows.
  std::vector<FactorResidual> second;
  for (FactorId id = 5; id <= 10; ++id) second.push_back(frameFactor(id, "cam0", 3, id <= 6 ? reject : keep, 10, 4));
  d = policy.decide(second, {});
  EXPECT_EQ(d.remove, (Ids{5, 6, 7, 8, 9, 10}));
  ASSERT_EQ(d.degraded.size(), 1u);
  EXPECT_EQ(d.degraded[0], (DegradedPair{'V', 3, "cam0"}));
  // Without the tallies (a policy input that lacks them) the window's factors are N^all.
  for (FactorResidual& f : second) f.frame_all = f.frame_removed = 0;
  d = policy.decide(second, {});
  EXPECT_EQ(d.remove, (Ids{5, 6}));
  EXPECT_TRUE(d.degraded.empty());
}

TEST(ChiSquarePolicyFrames, TwoCamerasOnOneKeyframeAreTwoFrames) {
  ChiSquarePolicy policy = configured("{}");
  const double reject = 2.0 * kTable099[2];
  const double keep = 0.5 * kTable099[2];
  std::vector<FactorResidual> factors;
  // cam0: 3 of 4 rejected (degraded, all go); cam1: 1 of 4 (only that one goes). Judged as one
  // group of 8 (4 of 8 = 50 %), neither would be degraded.
  for (FactorId id = 1; id <= 4; ++id) factors.push_back(frameFactor(id, "cam0", 2, id <= 3 ? reject : keep, 4, 0));
  for (FactorId id = 11; id <= 14; ++id) factors.push_back(frameFactor(id, "cam1", 2, id == 11 ? reject : keep, 4, 0));
  const PolicyDecision d = policy.decide(factors, {});
  EXPECT_EQ(d.remove, (Ids{1, 2, 3, 4, 11}));
  ASSERT_EQ(d.degraded.size(), 1u);
  EXPECT_EQ(d.degraded[0], (DegradedPair{'V', 2, "cam0"}));
}

}  // namespace
}  // namespace vilog::policies
