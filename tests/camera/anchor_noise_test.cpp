// whiteningWithAnchorNoise (plugins/camera/anchor_noise.h): the reprojection residual of an
// inverse-depth feature carries its anchor's pixel noise as well as the observer's. On a short
// baseline (10 cm at 10 m, both pixels noisy, σ = 0.7 px) the residual whitened by the observer's
// pixels alone has about twice the unit covariance, and a χ² test at 0.99 rejects far more than
// 1 % of clean observations; whitened for both, its covariance is the identity and the test
// rejects about 1 %.
#include "anchor_noise.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "reprojection_factor.h"
#include "vilog/pose.h"
#include "vilog/state_names.h"

namespace vilog::camera {
namespace {

using Eigen::Matrix2d;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kSigmaPx = 0.7;
constexpr double kChi2Two99 = 9.2103;

// A pinhole's whitening at any pixel: focal 1000 px over σ.
Matrix2d pinholeWhitening() { return Matrix2d::Identity() * (1000.0 / kSigmaPx); }

TEST(AnchorNoise, APinholesTwoPixelsDoubleTheVariance) {
  const Matrix2d S = pinholeWhitening();
  const Matrix2d S_both = whiteningWithAnchorNoise(S, S);
  EXPECT_TRUE(S_both.isApprox(S / std::sqrt(2.0), 1e-12));
  // A lens whose Jacobians differ at the two pixels: S' (S' )ᵀ⁻¹ is the sum of both covariances.
  Matrix2d S_i, S_j;
  S_i << 980.0, 15.0, -4.0, 1010.0;
  S_j << 1040.0, -9.0, 11.0, 1022.0;
  S_i /= kSigmaPx;
  S_j /= kSigmaPx;
  const Matrix2d W = whiteningWithAnchorNoise(S_i, S_j);
  const Matrix2d cov_both = (S_j.inverse() * S_j.inverse().transpose() + S_i.inverse() * S_i.inverse().transpose());
  EXPECT_TRUE((W * cov_both * W.transpose()).isApprox(Matrix2d::Identity(), 1e-9));
  // Nothing to be had from a singular or non-finite anchor whitening: the observer's alone.
  EXPECT_EQ(whiteningWithAnchorNoise(Matrix2d::Zero(), S_j), S_j);
  Matrix2d bad = S_i;
  bad(0, 0) = std::nan("");
  EXPECT_EQ(whiteningWithAnchorNoise(bad, S_j), S_j);
}

TEST(AnchorNoise, CleanResidualsAreUnitCovarianceAndPassTheTestAtItsRate) {
  // Camera frames = body frames (T_b_c the identity), j 10 cm to the side of i, a point 10 m
  // ahead; the factor at the true poses and the true inverse depth, both pixels noisy.
  const Pose T_w_i;
  const Pose T_w_j(Vector3d(0.1, 0.0, 0.0), Eigen::Quaterniond::Identity());
  const Vector3d p_w(0.8, -0.5, 10.0);
  const double lambda = 1.0 / p_w.z();
  const Vector2d xy_i(p_w.x() / p_w.z(), p_w.y() / p_w.z());
  const Vector3d p_j = T_w_j.inverse() * p_w;
  const Vector2d xy_j(p_j.x() / p_j.z(), p_j.y() / p_j.z());
  const Matrix2d S = pinholeWhitening();
  ReprojectionFactor::Calibration calibration;
  calibration.T_b_c = Pose();
  double x_i[7], x_j[7];
  T_w_i.toArray(x_i);
  T_w_j.toArray(x_j);
  const double* parameters[] = {x_i, x_j, &lambda};
  std::mt19937 rng(7);
  std::normal_distribution<double> pixel(0.0, kSigmaPx / 1000.0);  // σ in normalised units
  const int n = 20000;
  Matrix2d cov_alone = Matrix2d::Zero(), cov_both = Matrix2d::Zero();
  int rejected_alone = 0, rejected_both = 0;
  const Matrix2d S_both = whiteningWithAnchorNoise(S, S);
  for (int k = 0; k < n; ++k) {
    ReprojectionFactor::Observation anchor, observer;
    anchor.keyframe = 1;
    anchor.xy = xy_i + Vector2d(pixel(rng), pixel(rng));
    observer.keyframe = 2;
    observer.xy = xy_j + Vector2d(pixel(rng), pixel(rng));
    for (const bool both : {false, true}) {
      const ReprojectionFactor factor(state_names::feature("cam0", 1), anchor, observer, both ? S_both : S, calibration);
      Vector2d e;
      ASSERT_TRUE(factor.evaluate(parameters, e.data(), nullptr));
      (both ? cov_both : cov_alone) += e * e.transpose() / n;
      (both ? rejected_both : rejected_alone) += e.squaredNorm() > kChi2Two99;
    }
  }
  EXPECT_TRUE(cov_both.isApprox(Matrix2d::Identity(), 0.05)) << cov_both;
  EXPECT_TRUE(cov_alone.isApprox(2.0 * Matrix2d::Identity(), 0.05)) << cov_alone;
  const double rate_both = static_cast<double>(rejected_both) / n;
  const double rate_alone = static_cast<double>(rejected_alone) / n;
  EXPECT_NEAR(rate_both, 0.01, 0.003);
  EXPECT_GT(rate_alone, 0.08);  // exp(−9.21 / 4) = 10 %
}

}  // namespace
}  // namespace vilog::camera
