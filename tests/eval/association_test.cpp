// Time association with evo's sync.associate_trajectories semantics, and index matching.
#include "eval/association.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <algorithm>
#include <random>

#include "vilog/errors.h"

namespace vilog::eval {
namespace {

Trajectory stamps(const std::vector<Timestamp>& ns) {
  Trajectory t;
  for (const Timestamp s : ns) {
    StampedPose pose;
    pose.t = s;
    t.push_back(pose);
  }
  return t;
}

constexpr Timestamp kMs = 1'000'000;

/// evo's algorithm transcribed literally (matching_time_indices + associate_trajectories with
/// numpy argmin), in double seconds: the oracle for the randomised comparison.
Association evoReference(const Trajectory& est, const Trajectory& ref, double max_diff) {
  const bool snd_longer = est.size() > ref.size();
  const Trajectory& shorter = snd_longer ? ref : est;
  const Trajectory& longer = snd_longer ? est : ref;
  std::vector<std::size_t> short_ids, long_ids;
  for (std::size_t i = 0; i < shorter.size(); ++i) {
    const double stamp = toEvoSeconds(shorter[i].t);
    std::size_t argmin = 0;
    double best = std::abs(toEvoSeconds(longer[0].t) - stamp);
    for (std::size_t j = 1; j < longer.size(); ++j) {
      const double diff = std::abs(toEvoSeconds(longer[j].t) - stamp);
      if (diff < best) {
        best = diff;
        argmin = j;
      }
    }
    if (best <= max_diff) {
      short_ids.push_back(i);
      long_ids.push_back(argmin);
    }
  }
  Association a;
  a.estimate_ids = snd_longer ? long_ids : short_ids;
  a.groundtruth_ids = snd_longer ? short_ids : long_ids;
  return a;
}

TEST(AssociateByTime, NearestWithinMaxDiff) {
  const Trajectory gt = stamps({0, 10 * kMs, 20 * kMs, 30 * kMs, 40 * kMs});
  const Trajectory est = stamps({1 * kMs, 19 * kMs, 26 * kMs, 100 * kMs});
  const Association a = associateByTime(est, gt);
  EXPECT_EQ(a.estimate_ids, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(a.groundtruth_ids, (std::vector<std::size_t>{0, 2, 3}));
}

// 1/512 s: stamps and differences in these units are exact doubles, so ties are true ties.
constexpr Timestamp kTick = 1'953'125;

TEST(AssociateByTime, TieGoesToTheEarlierPoseAsNumpyArgmin) {
  const Trajectory gt = stamps({0, 4 * kTick, 8 * kTick});
  const Trajectory est = stamps({2 * kTick, 6 * kTick});
  const Association a = associateByTime(est, gt);
  EXPECT_EQ(a.groundtruth_ids, (std::vector<std::size_t>{0, 1}));
}

TEST(AssociateByTime, MaxDiffIsInclusiveInDoubleSeconds) {
  // |0.01 - 0| is exactly the double 0.01: accepted. One nanosecond more is not.
  EXPECT_EQ(associateByTime(stamps({10 * kMs}), stamps({0, 500 * kMs})).size(), 1u);
  EXPECT_THROW(associateByTime(stamps({10 * kMs + 1}), stamps({0, 500 * kMs})), InputError);
  // At Unix-epoch magnitudes the difference is taken between doubles, as in evo: 10 ms after a
  // stamp of 1.4e9 s is not exactly 0.01 apart any more, and the decision follows the doubles.
  const Timestamp t0 = 1403715523'000'000'000;
  const bool evo_accepts = toEvoSeconds(t0 + 10 * kMs) - toEvoSeconds(t0) <= 0.01;
  EXPECT_EQ(associateByTime(stamps({t0 + 10 * kMs}), stamps({t0, t0 + 900 * kMs})).size() == 1,
            evo_accepts);
}

TEST(AssociateByTime, ShorterTrajectorySearchesTheLongerOne) {
  // The ground truth is shorter here: each ground-truth pose picks its nearest estimate pose,
  // and estimate poses in between stay unmatched.
  const Trajectory gt = stamps({4 * kTick, 20 * kTick});
  const Trajectory est =
      stamps({0, 3 * kTick, 5 * kTick, 12 * kTick, 19 * kTick, 22 * kTick});
  const Association a = associateByTime(est, gt);
  EXPECT_EQ(a.groundtruth_ids, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(a.estimate_ids, (std::vector<std::size_t>{1, 4}));  // 3 before 5 on the tie
}

TEST(AssociateByTime, LongerPosesMayBeUsedTwice) {
  // evo does not enforce a one-to-one matching: two estimate poses near the same ground-truth
  // pose both take it.
  const Trajectory gt = stamps({0, 40 * kTick, 80 * kTick});
  const Trajectory est = stamps({39 * kTick, 41 * kTick});
  const Association a = associateByTime(est, gt);
  EXPECT_EQ(a.estimate_ids, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(a.groundtruth_ids, (std::vector<std::size_t>{1, 1}));
}

TEST(AssociateByTime, EqualLengthsMeanTheEstimateSearches) {
  // evo: snd_longer = len(est) > len(ref) is false, so the estimate is the searching side. (Had
  // the ground truth searched, the result would be {(0, 0), (0, 1)}.)
  const Trajectory gt = stamps({0, 3 * kTick, 40 * kTick});
  const Trajectory est = stamps({2 * kTick, 4 * kTick, 200 * kTick});
  const Association a = associateByTime(est, gt);
  EXPECT_EQ(a.estimate_ids, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(a.groundtruth_ids, (std::vector<std::size_t>{1, 1}));
}

TEST(AssociateByTime, DuplicateStampsTakeTheFirst) {
  const Trajectory gt = stamps({0, 4 * kTick, 4 * kTick, 8 * kTick, 12 * kTick});
  EXPECT_EQ(associateByTime(stamps({5 * kTick}), gt).groundtruth_ids,
            (std::vector<std::size_t>{1}));
  EXPECT_EQ(associateByTime(stamps({3 * kTick}), gt).groundtruth_ids,
            (std::vector<std::size_t>{1}));
  // Duplicates on the searching side both match.
  EXPECT_EQ(associateByTime(stamps({8 * kTick, 8 * kTick}), gt).groundtruth_ids,
            (std::vector<std::size_t>{3, 3}));
}

TEST(AssociateByTime, Errors) {
  EXPECT_THROW(associateByTime(stamps({0}), stamps({1'000 * kMs})), InputError);
  EXPECT_THROW(associateByTime(stamps({}), stamps({0})), InputError);
  EXPECT_THROW(associateByTime(stamps({0, 20 * kMs, 10 * kMs}), stamps({0, 10 * kMs})),
               InputError);
  try {
    associateByTime(stamps({0}), stamps({2'000 * kMs}));
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("max. time difference 0.01 s"), std::string::npos)
        << e.what();
  }
}

TEST(AssociateByTime, AgreesWithALiteralTranscriptionOfEvo) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<Timestamp> step(1 * kMs, 40 * kMs);
  std::uniform_int_distribution<int> coin(0, 9);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Timestamp> a_ns, b_ns;
    Timestamp a = 1305031098'000'000'000 + step(rng), b = 1305031098'000'000'000 + step(rng);
    const int n_a = 5 + coin(rng) * 7, n_b = 5 + coin(rng) * 7;
    for (int i = 0; i < n_a; ++i) {
      a_ns.push_back(a);
      if (coin(rng) != 0) a += step(rng);  // sometimes a duplicate stamp
    }
    for (int i = 0; i < n_b; ++i) {
      // Round some stamps to 10 ms so that ties and exact boundaries occur.
      b_ns.push_back(coin(rng) < 5 ? b - b % (10 * kMs) : b);
      b += 10 * kMs * (1 + coin(rng) % 2);
    }
    std::sort(b_ns.begin(), b_ns.end());
    const Trajectory est = stamps(a_ns), gt = stamps(b_ns);
    const Association expected = evoReference(est, gt, kEvoMaxTimeDiff);
    if (expected.size() == 0) {
      EXPECT_THROW(associateByTime(est, gt), InputError);
      continue;
    }
    const Association actual = associateByTime(est, gt);
    EXPECT_EQ(actual.estimate_ids, expected.estimate_ids) << "trial " << trial;
    EXPECT_EQ(actual.groundtruth_ids, expected.groundtruth_ids) << "trial " << trial;
  }
}

TEST(AssociateByIndex, PairsPoseIWithPoseI) {
  const Association a = associateByIndex(stamps({0, 1, 2}), stamps({5, 6, 7}));
  EXPECT_EQ(a.estimate_ids, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(a.groundtruth_ids, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_THROW(associateByIndex(stamps({0, 1}), stamps({0, 1, 2})), InputError);
}

TEST(SelectPoses, KeepsOrderAndRepeats) {
  const Trajectory t = stamps({10, 20, 30});
  const Trajectory s = selectPoses(t, {2, 0, 0});
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].t, 30);
  EXPECT_EQ(s[2].t, 10);
}

TEST(EvoSeconds, IsTheCorrectlyRoundedDecimalValue) {
  EXPECT_EQ(toEvoSeconds(1403715524907143168), 1403715524.907143168);
  EXPECT_EQ(toEvoSeconds(1305031098665900000), 1305031098.6659);
  EXPECT_EQ(toEvoSeconds(-1'500'000'000), -1.5);
  EXPECT_EQ(toEvoSeconds(0), 0.0);
  EXPECT_EQ(toEvoSeconds(1), 1e-9);
}

}  // namespace
}  // namespace vilog::eval
