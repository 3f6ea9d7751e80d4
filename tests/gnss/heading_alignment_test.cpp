// The closed-form heading alignment: a 30 m track with a turn, seen in a frame rotated by a
// known yaw and offset, recovered exactly without noise, roughly with 5 cm noise, and with a
// 15 m multipath outlier among the fixes dropped by the retry.
#include "heading_alignment.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace vilog::gnss {
namespace {

constexpr double kPi = 3.14159265358979323846;

// An L-shaped ENU track: 20 m east then 10 m north, a fix every 1.5 m, gently climbing.
std::vector<Eigen::Vector3d> track() {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i <= 13; ++i) points.emplace_back(1.5 * i, 0.0, 0.02 * i);
  for (int i = 1; i <= 7; ++i) points.emplace_back(19.5, 1.5 * i, 0.26 + 0.02 * i);
  return points;
}

// The estimator's frame: p_old = T_old_enu · p_enu, with T_enu_old = (Rz(yaw), t).
struct Frame {
  double yaw = 73.0 * kPi / 180.0;
  Eigen::Vector3d t{104.0, -37.5, 2.25};
  Eigen::Vector3d toOld(const Eigen::Vector3d& p_enu) const {
    return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).inverse() * (p_enu - t);
  }
};

std::vector<AlignmentPair> pairs(const Frame& frame, double noise_m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<AlignmentPair> out;
  for (const Eigen::Vector3d& p_enu : track()) {
    const Eigen::Vector3d n(normal(rng), normal(rng), normal(rng));
    out.push_back(AlignmentPair{frame.toOld(p_enu), p_enu + noise_m * n});
  }
  return out;
}

double yawError(double a, double b) { return std::abs(std::remainder(a - b, 2 * kPi)); }

TEST(HeadingAlignment, NoiseFreeIsExact) {
  const Frame frame;
  const auto result = alignHeading(pairs(frame, 0.0, 1), AlignmentOptions{});
  ASSERT_TRUE(result.has_value());
  EXPECT_LT(yawError(result->yaw_rad, frame.yaw), 1e-9);
  EXPECT_LT((result->T_enu_old.p - frame.t).norm(), 1e-9);
  const Eigen::Quaterniond q_expected(Eigen::AngleAxisd(frame.yaw, Eigen::Vector3d::UnitZ()));
  EXPECT_LT(result->T_enu_old.q.angularDistance(q_expected), 1e-9);
  EXPECT_LT(result->rms_m, 1e-9);
  EXPECT_EQ(result->used.size(), track().size());
  EXPECT_TRUE(result->rejected.empty());
}

TEST(HeadingAlignment, NegativeAndLargeYaws) {
  for (double yaw_deg : {-170.0, -45.0, 0.0, 179.0}) {
    Frame frame;
    frame.yaw = yaw_deg * kPi / 180.0;
    const auto result = alignHeading(pairs(frame, 0.0, 1), AlignmentOptions{});
    ASSERT_TRUE(result.has_value());
    EXPECT_LT(yawError(result->yaw_rad, frame.yaw), 1e-9) << yaw_deg;
  }
}

TEST(HeadingAlignment, FiveCentimetreNoise) {
  const Frame frame;
  const auto result = alignHeading(pairs(frame, 0.05, 7), AlignmentOptions{});
  ASSERT_TRUE(result.has_value());
  // 20 fixes of 5 cm over ~22 m: σ_yaw ≈ 0.05 / (√20 · ~8 m) ≈ 1.4e-3 rad.
  EXPECT_LT(yawError(result->yaw_rad, frame.yaw), 6e-3);
  // The translation absorbs yaw error × distance to the old frame's origin (~110 m here), so
  // check the mapping of the track itself against the noise-free ENU positions.
  for (const Eigen::Vector3d& p_enu : track()) {
    EXPECT_LT((result->T_enu_old * frame.toOld(p_enu) - p_enu).norm(), 0.08);
  }
  EXPECT_GT(result->rms_m, 0.03);
  EXPECT_LT(result->rms_m, 0.15);
  EXPECT_TRUE(result->rejected.empty());
}

TEST(HeadingAlignment, OutlierIsDroppedByTheRetry) {
  const Frame frame;
  std::vector<AlignmentPair> input = pairs(frame, 0.05, 11);
  input[9].p_enu += Eigen::Vector3d(9.0, -12.0, 0.0);  // 15 m multipath jump
  // Without the retry the fit is visibly off.
  AlignmentOptions lax;
  lax.max_rms_m = 100.0;
  lax.outlier_factor = 1e9;
  const auto skewed = alignHeading(input, lax);
  ASSERT_TRUE(skewed.has_value());
  EXPECT_GT(skewed->rms_m, 1.0);
  // With it: the outlier (and only it) goes and the yaw is as good as without it.
  const auto result = alignHeading(input, AlignmentOptions{});
  ASSERT_TRUE(result.has_value());
  ASSERT_EQ(result->rejected.size(), 1u);
  EXPECT_EQ(result->rejected[0], 9u);
  EXPECT_EQ(result->used.size(), input.size() - 1);
  EXPECT_LT(yawError(result->yaw_rad, frame.yaw), 6e-3);
  EXPECT_GT(yawError(skewed->yaw_rad, frame.yaw), 3.0 * yawError(result->yaw_rad, frame.yaw));
  EXPECT_LT(result->rms_m, 0.15);
}

TEST(HeadingAlignment, AnOutlierUnderTheRmsGateIsDroppedAgainstTheMedian) {
  // A 1.5 m multipath fix among 5 cm ones: the RMS stays under a lax gate (3 m), but the
  // residual is > 5x the median, so it still goes; clean data lose nothing to the median rule.
  const Frame frame;
  std::vector<AlignmentPair> input = pairs(frame, 0.05, 12);
  AlignmentOptions gate;
  gate.max_rms_m = 3.0;
  const auto clean = alignHeading(input, gate);
  ASSERT_TRUE(clean.has_value());
  EXPECT_TRUE(clean->rejected.empty());
  input[3].p_enu += Eigen::Vector3d(0.9, 1.2, 0.0);
  const auto result = alignHeading(input, gate);
  ASSERT_TRUE(result.has_value());
  ASSERT_EQ(result->rejected.size(), 1u);
  EXPECT_EQ(result->rejected[0], 3u);
  gate.outlier_factor = 1e9;  // without the median rule it is kept
  const auto kept = alignHeading(input, gate);
  ASSERT_TRUE(kept.has_value());
  EXPECT_TRUE(kept->rejected.empty());
}

TEST(HeadingAlignment, RefusesShortOrFewOrStaticTracks) {
  const Frame frame;
  std::vector<AlignmentPair> input = pairs(frame, 0.0, 1);
  // Too few.
  EXPECT_FALSE(alignHeading({input.begin(), input.begin() + 4}, AlignmentOptions{}).has_value());
  // Too short: the first 8 fixes span 10.5 m < 20 m.
  EXPECT_FALSE(alignHeading({input.begin(), input.begin() + 8}, AlignmentOptions{}).has_value());
  EXPECT_NEAR(horizontalSpan(input), std::hypot(19.5, 10.5), 1e-12);
  // Static: all at one place.
  std::vector<AlignmentPair> still(6, input[0]);
  AlignmentOptions no_span;
  no_span.min_span_m = 0.0;
  EXPECT_FALSE(alignHeading(still, no_span).has_value());
  // Everything inconsistent: fails rather than fitting garbage.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uniform(-50.0, 50.0);
  for (AlignmentPair& pair : input) pair.p_old = Eigen::Vector3d(uniform(rng), uniform(rng), 0.0);
  EXPECT_FALSE(alignHeading(input, AlignmentOptions{}).has_value());
}

}  // namespace
}  // namespace vilog::gnss
