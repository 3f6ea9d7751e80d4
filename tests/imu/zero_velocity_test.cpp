// The static start's zero-velocity updates: MotionOnsetDetector on readings at rest, then
// accelerating or turning (the onset within one detector window of the true one, rest never
// declared after it), and ZeroVelocityFactor through the conformance kit.
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "imu_noise.h"
#include "motion_onset.h"
#include "state/state_registry.h"
#include "vilog/conformance/factor_checks.h"
#include "vilog/constants.h"
#include "vilog/state_names.h"
#include "vilog/so3.h"
#include "zero_rotation_factor.h"
#include "zero_velocity_factor.h"

namespace vilog::imu {
namespace {

// Readings at 200 Hz from t = 10 s: at rest (FRD body, roll π) until `onset_s`, then a
// constant extra specific force `accel_b` and body rate `gyro_b`; white noise of the default
// ImuNoise densities.
std::vector<ImuSample> restThenMove(double onset_s, double end_s, const Eigen::Vector3d& accel_b,
                                    const Eigen::Vector3d& gyro_b, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto gauss = [&] { return Eigen::Vector3d(n01(rng), n01(rng), n01(rng)); };
  const ImuNoise noise;
  const double dt = 0.005;
  const Eigen::Vector3d f_rest(0.0, 0.0, -kGravity), bg(1e-3, -2e-3, 5e-4);
  std::vector<ImuSample> out;
  for (int k = 0; 10.0 + k * dt <= end_s; ++k) {
    const double t = 10.0 + k * dt;
    ImuSample s;
    s.stamp = fromSeconds(10.0) + static_cast<Timestamp>(k) * 5'000'000;
    s.accel_b = f_rest + noise.accelerometer_noise_density / std::sqrt(dt) * gauss();
    s.gyro_b = bg + noise.gyroscope_noise_density / std::sqrt(dt) * gauss();
    if (t >= onset_s) {
      s.accel_b += accel_b;
      s.gyro_b += gyro_b;
    }
    out.push_back(s);
  }
  return out;
}

MotionOnsetDetector detectorAtRestFrom(double t_s) {
  return MotionOnsetDetector(MotionOnsetDetector::Options{},
                             Eigen::Vector3d(0.0, 0.0, -kGravity),
                             Eigen::Vector3d(1e-3, -2e-3, 5e-4), fromSeconds(t_s));
}

TEST(MotionOnsetDetector, FindsTheStartOfAGentleAcceleration) {
  // 0.3 m/s² forward: a car pulling away gently.
  MotionOnsetDetector detector = detectorAtRestFrom(11.0);
  for (const ImuSample& s : restThenMove(20.0, 22.0, Eigen::Vector3d(0.3, 0, 0),
                                         Eigen::Vector3d::Zero(), 3)) {
    detector.add(s);
  }
  ASSERT_TRUE(detector.onset().has_value());
  const double onset = toSeconds(*detector.onset());
  const double window = MotionOnsetDetector::Options{}.window_s;
  EXPECT_GT(onset, 20.0 - window);
  EXPECT_LE(onset, 20.0);
  EXPECT_LT(toSeconds(detector.quietUntil()), onset);
  EXPECT_TRUE(detector.atRest(fromSeconds(15.0)));
  EXPECT_FALSE(detector.atRest(fromSeconds(10.5))) << "before the rest the detector was told of";
  EXPECT_FALSE(detector.atRest(fromSeconds(20.0)));
  EXPECT_TRUE(detector.moving(fromSeconds(20.0)));
  EXPECT_FALSE(detector.moving(fromSeconds(19.0)));
}

TEST(MotionOnsetDetector, FindsATurnOnTheSpot) {
  // 1°/s about the vertical, no specific-force change.
  MotionOnsetDetector detector = detectorAtRestFrom(11.0);
  for (const ImuSample& s : restThenMove(14.0, 15.0, Eigen::Vector3d::Zero(),
                                         Eigen::Vector3d(0, 0, 0.01745), 4)) {
    detector.add(s);
  }
  ASSERT_TRUE(detector.onset().has_value());
  EXPECT_NEAR(toSeconds(*detector.onset()), 14.0 - 0.1, 0.1 + 1e-9);
}

TEST(MotionOnsetDetector, NoiseAloneIsRest) {
  // 60 s at rest, never declared moving (the thresholds are > 10 σ of a window's mean); rest
  // is certain up to the start of the last full window.
  MotionOnsetDetector detector = detectorAtRestFrom(11.0);
  const auto samples = restThenMove(1e9, 71.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 5);
  for (const ImuSample& s : samples) detector.add(s);
  EXPECT_FALSE(detector.onset().has_value());
  EXPECT_NEAR(toSeconds(detector.quietUntil()), 71.0 - 0.2, 0.01);
  EXPECT_TRUE(detector.atRest(fromSeconds(70.5)));
  EXPECT_FALSE(detector.atRest(fromSeconds(70.9))) << "not examined in a full window yet";
}

TEST(MotionOnsetDetector, VibrationIsMotion) {
  // Zero-mean shaking (5 Hz, 1 m/s²): the mean barely moves, the standard deviation does.
  MotionOnsetDetector detector = detectorAtRestFrom(11.0);
  for (ImuSample s : restThenMove(1e9, 16.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 6)) {
    const double t = toSeconds(s.stamp);
    if (t >= 13.0) s.accel_b.x() += std::sin(2.0 * M_PI * 5.0 * (t - 13.0));
    detector.add(s);
  }
  ASSERT_TRUE(detector.onset().has_value());
  EXPECT_NEAR(toSeconds(*detector.onset()), 13.0 - 0.1, 0.1 + 1e-9);
}

TEST(ZeroVelocityFactor, PassesTheKit) {
  kernel::StateRegistryImpl registry;
  double sb[9] = {0, 0, 0, 0.01, -0.02, 0.03, 1e-3, 2e-3, -1e-3};
  registry.create(state_names::navSpeedBias(4), ManifoldKind::kEuclidean, 9, sb, "kernel", 4);
  const ZeroVelocityFactor factor(4, 0.005);
  EXPECT_EQ(factor.modality(), modality::kImu);
  EXPECT_EQ(factor.keyframe(), 4u);
  conformance::FactorCheckOptions options;
  options.expected_residual_dim = 3;
  conformance::Report report = conformance::checkFactor(factor, registry, options);
  EXPECT_TRUE(report.allPassed()) << report.format();

  // Moving at 1 cm/s: e = v / σ, and D = |e|² = (0.01 / 0.005)² · 1.
  double* x = registry.find(state_names::navSpeedBias(4));
  x[0] = 0.01;
  const double* params[] = {x};
  double e[3];
  ASSERT_TRUE(factor.evaluate(params, e, nullptr));
  EXPECT_DOUBLE_EQ(e[0], 2.0);
  EXPECT_DOUBLE_EQ(e[1], 0.0);
  options.expect_zero_residual = false;
  report = conformance::checkFactor(factor, registry, options);
  EXPECT_TRUE(report.allPassed()) << report.format();
  EXPECT_THROW(ZeroVelocityFactor(4, 0.0), std::invalid_argument);
}

// Puts a pose block [p, q x y z w] for keyframe k.
void putPose(kernel::StateRegistryImpl& registry, KeyframeId k, const Eigen::Vector3d& p,
             const Eigen::Quaterniond& q) {
  double x[7] = {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()};
  if (double* existing = registry.find(state_names::navPose(k))) {
    std::copy(x, x + 7, existing);
  } else {
    registry.create(state_names::navPose(k), ManifoldKind::kPose, 0, x, "kernel", k);
  }
}

TEST(ZeroRotationFactor, PassesTheKitAtRestAndAwayFromIt) {
  kernel::StateRegistryImpl registry;
  const Eigen::Quaterniond q_rest = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                                                       Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  putPose(registry, 3, Eigen::Vector3d(1, 2, 3), q_rest);
  putPose(registry, 4, Eigen::Vector3d(1, 2, 3.001), q_rest);  // positions do not matter
  const ZeroRotationFactor factor(3, 4, 1e-4);
  EXPECT_EQ(factor.modality(), modality::kImu);
  EXPECT_EQ(factor.keyframe(), 4u);
  conformance::FactorCheckOptions options;
  options.expected_residual_dim = 3;
  conformance::Report report = conformance::checkFactor(factor, registry, options);
  EXPECT_TRUE(report.allPassed()) << report.format();

  // Turned by 0.2 rad about a tilted axis: e = Log(R_iᵀ R_j) / σ, and the Jacobians still agree.
  const Eigen::Vector3d turn(0.1, -0.15, 0.08);
  putPose(registry, 4, Eigen::Vector3d(1, 2, 3), (q_rest * so3::exp(turn)).normalized());
  const double* params[] = {registry.find(state_names::navPose(3)), registry.find(state_names::navPose(4))};
  double e[3];
  ASSERT_TRUE(factor.evaluate(params, e, nullptr));
  EXPECT_LT((Eigen::Vector3d(e[0], e[1], e[2]) - turn / 1e-4).norm(), 1e-6);
  options.expect_zero_residual = false;
  report = conformance::checkFactor(factor, registry, options);
  EXPECT_TRUE(report.allPassed()) << report.format();
  EXPECT_THROW(ZeroRotationFactor(3, 4, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace vilog::imu
