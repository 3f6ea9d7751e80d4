// APE, RPE, their pose relations and evo's statistics on small cases with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "eval/ape.h"
#include "eval/pose_relation.h"
#include "eval/rpe.h"
#include "eval/statistics.h"
#include "vilog/errors.h"

namespace vilog::eval {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Matrix4d se3(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = p;
  return T;
}

/// Poses at the given positions, identity orientation.
PoseMatrices path(const std::vector<Eigen::Vector3d>& positions) {
  PoseMatrices poses;
  for (const auto& p : positions) poses.push_back(se3(Eigen::Matrix3d::Identity(), p));
  return poses;
}

/// A curvy trajectory with turning orientations.
Trajectory wiggle(int n) {
  Trajectory t;
  for (int i = 0; i < n; ++i) {
    StampedPose pose;
    pose.t = static_cast<Timestamp>(i) * 50'000'000;
    pose.T_w_b.p = Eigen::Vector3d(0.2 * i, std::sin(0.2 * i), 0.05 * i * i / n);
    pose.T_w_b.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitZ()) *
                                      Eigen::AngleAxisd(0.05 * i, Eigen::Vector3d::UnitX()));
    t.push_back(pose);
  }
  return t;
}

TEST(Statistics, AsEvoComputesThem) {
  const ErrorStatistics s = computeStatistics({4.0, 1.0, 3.0, 2.0});
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);            // mean of the two middle values
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));   // population std (ddof = 0)
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(s.sse, 30.0);
  EXPECT_EQ(computeStatistics({5.0, 1.0, 3.0}).median, 3.0);
  EXPECT_EQ(computeStatistics({0.7}).std, 0.0);
  EXPECT_THROW(computeStatistics({}), std::invalid_argument);
  // Many values: the pairwise sums stay exact to rounding.
  std::vector<double> many(100001, 0.1);
  EXPECT_NEAR(computeStatistics(many).mean, 0.1, 1e-15);
}

TEST(PoseRelation, RotationAngle) {
  for (const double angle : {0.0, 1e-9, 0.3, 1.5, 3.0, M_PI - 1e-7, M_PI}) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(angle, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
    EXPECT_NEAR(rotationAngle(R), angle, 1e-12) << angle;
  }
  // Each of Markley's four branches (largest of trace, R00, R11, R22).
  for (const Eigen::Vector3d axis : {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                     Eigen::Vector3d::UnitZ()}) {
    EXPECT_NEAR(rotationAngle(Eigen::AngleAxisd(2.5, axis).toRotationMatrix()), 2.5, 1e-12);
  }
}

TEST(PoseRelation, ErrorValues) {
  const Eigen::Matrix4d E =
      se3(Eigen::AngleAxisd(10 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix(),
          Eigen::Vector3d(3, 0, 4));
  EXPECT_DOUBLE_EQ(poseError(E, PoseRelation::kTranslation), 5.0);
  EXPECT_NEAR(poseError(E, PoseRelation::kRotationAngleDeg), 10.0, 1e-12);
  EXPECT_NEAR(poseError(E, PoseRelation::kFull), (E - Eigen::Matrix4d::Identity()).norm(), 0.0);
  EXPECT_EQ(parsePoseRelation("angle_deg"), PoseRelation::kRotationAngleDeg);
  EXPECT_EQ(poseRelationTitle(PoseRelation::kFull), "full transformation");
  EXPECT_EQ(poseRelationUnit(PoseRelation::kTranslation), "m");
  EXPECT_THROW(parsePoseRelation("rot_part"), std::invalid_argument);
}

TEST(Ape, KnownOffsets) {
  const Trajectory gt = wiggle(20);
  Trajectory est = gt;
  const Eigen::Vector3d offset(0.3, -0.4, 1.2);  // |offset| = 1.3
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(7 * kDeg, Eigen::Vector3d(1, 1, 0).normalized()));
  for (StampedPose& p : est) {
    p.T_w_b.p += offset;
    p.T_w_b.q = p.T_w_b.q * turn;
  }
  for (const double e : computeApe(est, gt, PoseRelation::kTranslation)) EXPECT_NEAR(e, 1.3, 1e-12);
  for (const double e : computeApe(est, gt, PoseRelation::kRotationAngleDeg)) {
    EXPECT_NEAR(e, 7.0, 1e-10);
  }
  // full: E = T_est⁻¹ T_ref, so ‖E − I‖ mixes both; check against the definition.
  const std::vector<double> full = computeApe(est, gt, PoseRelation::kFull);
  for (std::size_t i = 0; i < gt.size(); ++i) {
    const Eigen::Matrix4d E =
        poseMatrix(est[i].T_w_b).inverse() * poseMatrix(gt[i].T_w_b);
    EXPECT_NEAR(full[i], (E - Eigen::Matrix4d::Identity()).norm(), 1e-12);
  }
  EXPECT_THROW(computeApe(Trajectory(est.begin(), est.begin() + 3), gt,
                          PoseRelation::kTranslation),
               InputError);
}

TEST(RpePairs, ByIndex) {
  using P = IdPairs::value_type;
  EXPECT_EQ(pairsByIndex(10, 3, false), (IdPairs{P{0, 3}, P{3, 6}, P{6, 9}}));
  EXPECT_EQ(pairsByIndex(10, 3, true).size(), 7u);
  EXPECT_EQ(pairsByIndex(10, 3, true).back(), (P{6, 9}));
  EXPECT_EQ(pairsByIndex(5, 1, false).size(), 4u);
  EXPECT_TRUE(pairsByIndex(3, 3, false).empty());
}

TEST(RpePairs, ByPathConsecutive) {
  // Unit steps along x: the path reaches 2.5 m at pose 3, then again 3 poses later.
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 11; ++i) line.emplace_back(i, 0, 0);
  using P = IdPairs::value_type;
  EXPECT_EQ(pairsByPath(path(line), 2.5, 0.25, false), (IdPairs{P{3, 6}, P{6, 9}}));
  // Exactly Δ counts (>=): ids 2, 4, 6, 8, 10.
  EXPECT_EQ(pairsByPath(path(line), 2.0, 0.2, false),
            (IdPairs{P{2, 4}, P{4, 6}, P{6, 8}, P{8, 10}}));
}

TEST(RpePairs, ByPathAllPairs) {
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 6; ++i) line.emplace_back(i, 0, 0);
  using P = IdPairs::value_type;
  // From each start the pose 2 m further; from pose 4 only 1 m is left (|1 − 2| > 0.2).
  EXPECT_EQ(pairsByPath(path(line), 2.0, 0.2, true),
            (IdPairs{P{0, 2}, P{1, 3}, P{2, 4}, P{3, 5}}));
  // A standstill (equal positions): the first pose of the run is taken, as numpy's argmin.
  const std::vector<Eigen::Vector3d> pause = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 0, 0},
                                              {2, 0, 0}, {3, 0, 0}};
  EXPECT_EQ(pairsByPath(path(pause), 2.0, 0.2, true).front(), (P{0, 2}));
}

TEST(RpePairs, ByPathAllPairsAgreesWithALiteralTranscriptionOfEvo) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> step(-0.3, 0.5);
  std::uniform_int_distribution<int> coin(0, 4);
  std::vector<Eigen::Vector3d> walk = {{0, 0, 0}};
  for (int i = 0; i < 400; ++i) {
    walk.push_back(coin(rng) == 0 ? walk.back()  // standstills
                                  : walk.back() + Eigen::Vector3d(step(rng), step(rng), 0.1));
  }
  const PoseMatrices poses = path(walk);
  for (const double delta : {0.5, 2.0, 7.5}) {
    const double tol = 0.1 * delta;
    // evo: distances = accumulated; for i: argmin_k |(d[k] − d[i]) − Δ| over k > i.
    std::vector<double> d(walk.size(), 0.0);
    for (std::size_t k = 1; k < walk.size(); ++k) d[k] = d[k - 1] + (walk[k - 1] - walk[k]).norm();
    IdPairs expected;
    for (std::size_t i = 0; i + 1 < walk.size(); ++i) {
      std::size_t best = i + 1;
      for (std::size_t k = i + 2; k < walk.size(); ++k) {
        if (std::abs((d[k] - d[i]) - delta) < std::abs((d[best] - d[i]) - delta)) best = k;
      }
      if (!(std::abs((d[best] - d[i]) - delta) > tol)) expected.emplace_back(i, best);
    }
    EXPECT_EQ(pairsByPath(poses, delta, tol, true), expected) << delta;
  }
}

TEST(Rpe, ZeroForARigidlyMovedCopy) {
  // RPE does not see a constant world transform: T_est = S ∘ T_gt gives zero error.
  const Trajectory gt = wiggle(30);
  Trajectory est = gt;
  const Eigen::Quaterniond S_q(Eigen::AngleAxisd(1.0, Eigen::Vector3d(0, 1, 1).normalized()));
  const Eigen::Vector3d S_t(10, -3, 2);
  for (StampedPose& p : est) {
    p.T_w_b.p = S_q * p.T_w_b.p + S_t;
    p.T_w_b.q = S_q * p.T_w_b.q;
  }
  for (const PoseRelation relation :
       {PoseRelation::kTranslation, PoseRelation::kRotationAngleDeg, PoseRelation::kFull}) {
    RpeOptions options;
    options.relation = relation;
    options.delta = 2;
    const RpeResult r = computeRpe(est, gt, options);
    EXPECT_EQ(r.pairs.size(), 14u);
    for (const double e : r.errors) EXPECT_LT(e, 1e-9);
  }
}

TEST(Rpe, MeasuresTheRelativeMotionError) {
  // The estimate over-turns by 2° about the body z axis and over-shoots 0.1 m along body x at
  // each step: every consecutive pair shows exactly that error.
  const int n = 12;
  const Eigen::Matrix3d dR = Eigen::AngleAxisd(15 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix4d step = se3(dR, Eigen::Vector3d(1, 0, 0));
  const Eigen::Matrix4d bad_step =
      se3(dR * Eigen::AngleAxisd(2 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
          Eigen::Vector3d(1.1, 0, 0));
  PoseMatrices gt = {Eigen::Matrix4d::Identity()}, est = {Eigen::Matrix4d::Identity()};
  for (int i = 1; i < n; ++i) {
    gt.push_back(gt.back() * step);
    est.push_back(est.back() * bad_step);
  }
  RpeOptions options;
  options.relation = PoseRelation::kRotationAngleDeg;
  RpeResult r = computeRpe(est, gt, options);
  ASSERT_EQ(r.errors.size(), static_cast<std::size_t>(n - 1));
  for (const double e : r.errors) EXPECT_NEAR(e, 2.0, 1e-10);
  options.relation = PoseRelation::kTranslation;
  r = computeRpe(est, gt, options);
  // E = Q_rel⁻¹ P_rel: translation dRᵀ (1.1 − 1, 0, 0) → 0.1 m.
  for (const double e : r.errors) EXPECT_NEAR(e, 0.1, 1e-12);
}

TEST(Rpe, RejectsBadDeltas) {
  const Trajectory gt = wiggle(10);
  RpeOptions options;
  options.delta = 0;
  EXPECT_THROW(computeRpe(gt, gt, options), InputError);
  options.delta = 1.5;  // frames must be whole
  EXPECT_THROW(computeRpe(gt, gt, options), InputError);
  options.delta = 10;   // no pair among 10 poses
  EXPECT_THROW(computeRpe(gt, gt, options), InputError);
  options.unit = DeltaUnit::kMeters;
  options.delta = 1e6;
  EXPECT_THROW(computeRpe(gt, gt, options), InputError);
  EXPECT_EQ(parseDeltaUnit("m"), DeltaUnit::kMeters);
  EXPECT_EQ(parseDeltaUnit("frames"), DeltaUnit::kFrames);
  EXPECT_THROW(parseDeltaUnit("deg"), std::invalid_argument);
}

}  // namespace
}  // namespace vilog::eval
