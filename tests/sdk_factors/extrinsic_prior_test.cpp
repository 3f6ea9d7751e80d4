#include "vilog/factors/extrinsic_prior.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "state/state_registry.h"
#include "vilog/conformance/factor_checks.h"
#include "vilog/so3.h"

namespace vilog {
namespace {

using conformance::FactorCheckOptions;
using conformance::Report;

const Pose kPrior(Eigen::Vector3d(0.042, -0.018, -0.063),
                  Eigen::Quaterniond(Eigen::AngleAxisd(3.1, Eigen::Vector3d(0.02, 1.0, 0.01).normalized())));

class ExtrinsicPriorTest : public ::testing::Test {
 protected:
  void setBlock(const Pose& T) {
    double x[7];
    T.toArray(x);
    if (registry_.find("calib/lidar0/extrinsic") == nullptr) {
      registry_.create("calib/lidar0/extrinsic", ManifoldKind::kPose, 0, x, "lidar0");
    } else {
      std::copy(x, x + 7, registry_.find("calib/lidar0/extrinsic"));
    }
  }
  Eigen::Matrix<double, 6, 1> residual(const ExtrinsicPrior& f) {
    const double* p[] = {registry_.find("calib/lidar0/extrinsic")};
    Eigen::Matrix<double, 6, 1> e;
    EXPECT_TRUE(f.evaluate(p, e.data(), nullptr));
    return e;
  }
  kernel::StateRegistryImpl registry_;
};

TEST_F(ExtrinsicPriorTest, ZeroAtThePriorAndJacobiansOnTheManifold) {
  const ExtrinsicPrior prior("calib/lidar0/extrinsic", kPrior, 0.05, 2.0 * M_PI / 180.0);
  EXPECT_EQ(prior.modality(), modality::kPrior);
  EXPECT_EQ(prior.keyframe(), kNoKeyframe);
  setBlock(kPrior);
  EXPECT_LT(residual(prior).norm(), 1e-12);
  // Away from the prior (5 cm, 3°): the Jacobians against central differences on the pose
  // manifold, and the residual zero at the block's own value (the kit's consistent point).
  const Pose off(kPrior.p + Eigen::Vector3d(0.03, -0.04, 0.01),
                 so3::exp(Eigen::Vector3d(0.02, -0.03, 0.04)) * kPrior.q);
  setBlock(off);
  FactorCheckOptions options;
  options.expected_residual_dim = 6;
  options.expect_zero_residual = false;
  const Report report = conformance::checkFactor(prior, registry_, options);
  EXPECT_TRUE(report.allPassed()) << report.format();
}

TEST_F(ExtrinsicPriorTest, ResidualIsTheErrorInSigmas) {
  const double sigma_p = 0.05;
  const double sigma_rad = 2.0 * M_PI / 180.0;
  const ExtrinsicPrior prior("calib/lidar0/extrinsic", kPrior, sigma_p, sigma_rad);
  const Eigen::Vector3d dp(0.05, 0.0, -0.1);
  const Eigen::Vector3d dtheta(0.0, 2.0 * M_PI / 180.0, 0.0);  // 2° about y, left
  setBlock(Pose(kPrior.p + dp, so3::exp(dtheta) * kPrior.q));
  const Eigen::Matrix<double, 6, 1> e = residual(prior);
  EXPECT_NEAR(e(0), 1.0, 1e-12);
  EXPECT_NEAR(e(2), -2.0, 1e-12);
  EXPECT_NEAR(e(4), 1.0, 1e-9);
  EXPECT_NEAR(e(3), 0.0, 1e-9);
  EXPECT_NEAR(e(5), 0.0, 1e-9);
}

TEST(ScalarPrior, ZeroAtThePriorAndItsSlope) {
  kernel::StateRegistryImpl registry;
  const double x = 0.004;
  registry.create("calib/lidar0/dt", ManifoldKind::kEuclidean, 1, &x, "lidar0");
  const ScalarPrior prior("calib/lidar0/dt", 0.004, 0.01);
  EXPECT_EQ(prior.modality(), modality::kPrior);
  const double* p[] = {registry.find("calib/lidar0/dt")};
  double e = 1.0;
  double J = 0.0;
  double* jac[] = {&J};
  ASSERT_TRUE(prior.evaluate(p, &e, jac));
  EXPECT_EQ(e, 0.0);
  EXPECT_DOUBLE_EQ(J, 100.0);
  *registry.find("calib/lidar0/dt") = 0.024;
  ASSERT_TRUE(prior.evaluate(p, &e, nullptr));
  EXPECT_NEAR(e, 2.0, 1e-12);
}

}  // namespace
}  // namespace vilog
