// Umeyama alignment: recovers a known Sim(3) / SE(3), refuses degenerate input, and moves whole
// poses as evo's PosePath3D.align does.
#include "eval/umeyama.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "eval/ape.h"
#include "vilog/errors.h"

namespace vilog::eval {
namespace {

Eigen::Matrix3Xd randomPoints(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> d(0.0, 5.0);
  Eigen::Matrix3Xd x(3, n);
  for (int i = 0; i < n; ++i) x.col(i) = Eigen::Vector3d(d(rng), d(rng), d(rng));
  return x;
}

Eigen::Matrix3d someRotation() {
  return Eigen::AngleAxisd(2.1, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
}

TEST(Umeyama, RecoversAKnownSim3) {
  const Eigen::Matrix3d R = someRotation();
  const Eigen::Vector3d t(458074.6, 5429380.2, 162.9);  // UTM-like magnitudes
  const double s = 0.37;
  const Eigen::Matrix3Xd src = randomPoints(50, 1);
  const Eigen::Matrix3Xd dst = ((s * R) * src).colwise() + t;
  const Sim3Transform T = umeyamaAlignment(src, dst, true);
  EXPECT_NEAR(T.s, s, 1e-12);
  EXPECT_LT((T.R - R).norm(), 1e-10);
  EXPECT_LT((T.t - t).norm(), 1e-6);
  EXPECT_NEAR(T.R.determinant(), 1.0, 1e-12);
  const Eigen::Matrix4d expected_matrix = [&] {
    Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
    M.topLeftCorner<3, 3>() = s * R;
    M.topRightCorner<3, 1>() = t;
    return M;
  }();
  EXPECT_LT((T.matrix() - expected_matrix).norm(), 1e-6);
}

TEST(Umeyama, RecoversAKnownSe3AndKeepsUnitScaleWithoutScaling) {
  const Eigen::Matrix3d R = someRotation();
  const Eigen::Vector3d t(1.0, -2.0, 3.0);
  const Eigen::Matrix3Xd src = randomPoints(20, 2);
  const Eigen::Matrix3Xd dst = (R * src).colwise() + t;
  const Sim3Transform T = umeyamaAlignment(src, dst, false);
  EXPECT_EQ(T.s, 1.0);
  EXPECT_LT((T.R - R).norm(), 1e-12);
  EXPECT_LT((T.t - t).norm(), 1e-12);
  // With scaled data but no scale estimation, the scale stays 1 and the rotation is still found.
  const Eigen::Matrix3Xd scaled = ((3.0 * R) * src).colwise() + t;
  const Sim3Transform T1 = umeyamaAlignment(src, scaled, false);
  EXPECT_EQ(T1.s, 1.0);
  EXPECT_LT((T1.R - R).norm(), 1e-12);
}

TEST(Umeyama, ReturnsAProperRotationForMirroredData) {
  // A reflected point set: the best *rotation* is returned (det +1), as Kabsch's S matrix does.
  const Eigen::Matrix3Xd src = randomPoints(30, 3);
  Eigen::Matrix3Xd dst = src;
  dst.row(2) *= -1.0;
  const Sim3Transform T = umeyamaAlignment(src, dst, true);
  EXPECT_NEAR(T.R.determinant(), 1.0, 1e-12);
  EXPECT_GT(T.s, 0.0);
}

TEST(Umeyama, MatchesEigenUmeyama) {
  const Eigen::Matrix3Xd src = randomPoints(40, 4);
  const Eigen::Matrix3Xd dst = randomPoints(40, 5);  // unrelated: a genuine least-squares fit
  for (const bool scale : {false, true}) {
    const Sim3Transform T = umeyamaAlignment(src, dst, scale);
    EXPECT_LT((T.matrix() - Eigen::umeyama(src, dst, scale)).norm(), 1e-12);
  }
}

TEST(Umeyama, RefusesDegenerateInput) {
  Eigen::Matrix3Xd collinear(3, 5);
  for (int i = 0; i < 5; ++i) collinear.col(i) = Eigen::Vector3d(i, 2.0 * i, -i);
  EXPECT_THROW(umeyamaAlignment(collinear, collinear, false), InputError);
  const Eigen::Matrix3Xd one = randomPoints(1, 6);
  EXPECT_THROW(umeyamaAlignment(one, one, true), InputError);
  EXPECT_THROW(umeyamaAlignment(randomPoints(3, 7), randomPoints(4, 8), false), InputError);
  EXPECT_THROW(umeyamaAlignment(Eigen::Matrix3Xd(3, 0), Eigen::Matrix3Xd(3, 0), false),
               InputError);
  // Three non-collinear points are enough (rank 2).
  Eigen::Matrix3Xd three(3, 3);
  three << 0, 1, 0, 0, 0, 1, 0, 0, 0;
  EXPECT_NO_THROW(umeyamaAlignment(three, three, false));
}

TEST(AlignTrajectory, MovesWholePosesOntoTheGroundTruth) {
  // Ground truth: a helix with turning orientation. Estimate: the same in another frame and
  // scale, T_est = S⁻¹ ∘ T_gt. Aligning must bring positions *and* orientations back.
  Trajectory gt, est;
  const Eigen::Matrix3d R = someRotation();
  const Eigen::Vector3d t(4.0, -1.0, 0.5);
  const double s = 2.5;
  for (int i = 0; i < 30; ++i) {
    StampedPose pose;
    pose.t = static_cast<Timestamp>(i) * 100'000'000;
    pose.T_w_b.p = Eigen::Vector3d(std::cos(0.3 * i), std::sin(0.3 * i), 0.1 * i);
    pose.T_w_b.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d::UnitZ()));
    gt.push_back(pose);
    StampedPose e = pose;
    e.T_w_b.p = R.transpose() * (pose.T_w_b.p - t) / s;
    e.T_w_b.q = Eigen::Quaterniond(R.transpose()) * pose.T_w_b.q;
    est.push_back(e);
  }
  Trajectory aligned = est;
  const Sim3Transform T = alignTrajectory(aligned, gt, Alignment::kSim3);
  EXPECT_NEAR(T.s, s, 1e-12);
  for (const double e : computeApe(aligned, gt, PoseRelation::kTranslation)) EXPECT_LT(e, 1e-12);
  for (const double e : computeApe(aligned, gt, PoseRelation::kRotationAngleDeg)) {
    EXPECT_LT(e, 1e-6);
  }
  // The matrix path gives the same poses.
  PoseMatrices matrices = toPoseMatrices(est);
  alignPoses(matrices, toPoseMatrices(gt), Alignment::kSim3);
  for (std::size_t i = 0; i < est.size(); ++i) {
    EXPECT_LT((matrices[i] - poseMatrix(aligned[i].T_w_b)).norm(), 1e-12);
  }
  // kNone leaves the estimate alone and returns the identity.
  Trajectory untouched = est;
  const Sim3Transform I = alignTrajectory(untouched, gt, Alignment::kNone);
  EXPECT_EQ(I.matrix(), Eigen::Matrix4d::Identity());
  EXPECT_EQ(untouched[3].T_w_b.p, est[3].T_w_b.p);
  Trajectory short_est(est.begin(), est.begin() + 5);
  EXPECT_THROW(alignTrajectory(short_est, gt, Alignment::kSe3), InputError);
}

// A rotation about the trajectory's own line is fixed only by the points' distances from that
// line: 300 m of straight road with 2 cm of estimate noise leaves it free by degrees (ARE after
// alignment then measures the alignment), an L-shaped route of the same length pins it to
// thousandths of a degree.
TEST(AlignmentAxisSigma, IsLargeOnOneStraightAndSmallWithATurn) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.02);
  auto poses = [&](bool turn) {
    PoseMatrices gt, est;
    for (int i = 0; i < 300; ++i) {
      Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
      T.topRightCorner<3, 1>() = (!turn || i < 150) ? Eigen::Vector3d(i, 0.0, 0.01 * std::sin(0.3 * i))
                                                    : Eigen::Vector3d(150.0, i - 150.0, 0.0);
      gt.push_back(T);
      T.topRightCorner<3, 1>() += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      est.push_back(T);
    }
    alignPoses(est, gt, Alignment::kSe3);
    return alignmentAxisSigmaDeg(est, gt);
  };
  const double straight = poses(false);
  const double with_turn = poses(true);
  EXPECT_GT(straight, 1.0);
  EXPECT_LT(with_turn, 0.01);
  EXPECT_TRUE(alignmentRotationIsWeak(straight, 2.0));
  EXPECT_FALSE(alignmentRotationIsWeak(with_turn, 0.2));
  EXPECT_FALSE(alignmentRotationIsWeak(0.16, 2.7));  // uncertain, but far below the errors
  // Exactly on a line: nothing fixes it.
  PoseMatrices line(10, Eigen::Matrix4d::Identity());
  for (int i = 0; i < 10; ++i) line[i](0, 3) = i;
  EXPECT_TRUE(std::isinf(alignmentAxisSigmaDeg(line, line)));
}

TEST(Sim3Transform, ScalesThenMovesAsEvo) {
  Sim3Transform T;
  T.R = someRotation();
  T.t = Eigen::Vector3d(1, 2, 3);
  T.s = 2.0;
  Pose p(Eigen::Vector3d(0.5, -1.0, 4.0),
         Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX())));
  const Pose q = T.apply(p);
  EXPECT_LT((q.p - (T.R * (2.0 * p.p) + T.t)).norm(), 1e-12);
  EXPECT_LT((q.q.toRotationMatrix() - T.R * p.q.toRotationMatrix()).norm(), 1e-12);
  EXPECT_LT((T.apply(poseMatrix(p)) - poseMatrix(q)).norm(), 1e-12);
}

TEST(Alignment, ParsesNames) {
  EXPECT_EQ(parseAlignment("se3"), Alignment::kSe3);
  EXPECT_EQ(parseAlignment("sim3"), Alignment::kSim3);
  EXPECT_EQ(parseAlignment("none"), Alignment::kNone);
  EXPECT_EQ(alignmentName(Alignment::kSim3), "sim3");
  EXPECT_THROW(parseAlignment("SE3"), std::invalid_argument);
}

}  // namespace
}  // namespace vilog::eval
