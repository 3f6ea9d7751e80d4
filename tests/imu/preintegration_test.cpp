// Pre-integration against the exact motion of an analytic trajectory: the predicted state at
// the end of an interval, its second-order convergence, the first-order bias correction
// against re-integration, the bias Jacobians against finite differences, the re-integration
// trigger, and the read-out through one more interval (predictThrough) against adding it.
#include <gtest/gtest.h>

#include "imu_buffer.h"
#include "imu_test_util.h"
#include "preintegration.h"

namespace vilog::imu {
namespace {

using testing::AnalyticTrajectory;
using testing::angleBetween;
using testing::integrateAll;
using testing::readings;

struct Errors {
  double rot, vel, pos;
};

Errors predictionErrors(Timestamp period) {
  const AnalyticTrajectory traj;
  const Timestamp t0 = fromSeconds(2.0), t1 = fromSeconds(3.0);
  const Preintegration pre = integrateAll(readings(traj, t0, t1, period), ImuNoise{},
                                          Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const NavState j = pre.predict(traj.nav(2.0));
  const NavState truth = traj.nav(3.0);
  return {angleBetween(j.q_w_b, truth.q_w_b), (j.v_w - truth.v_w).norm(),
          (j.p_w_b - truth.p_w_b).norm()};
}

TEST(Preintegration, PredictsTheTruthOfAnAnalyticMotion) {
  const Errors e200 = predictionErrors(5'000'000);   // 200 Hz
  const Errors e1000 = predictionErrors(1'000'000);  // 1000 Hz
  // The motion turns at up to ~0.6 rad/s and accelerates at up to ~2.5 m/s²: mid-point
  // integration at 200 Hz is good to well below the sensor noise over 1 s.
  EXPECT_LT(e200.rot, 1e-5);
  EXPECT_LT(e200.vel, 1e-4);
  EXPECT_LT(e200.pos, 1e-4);
  EXPECT_LT(e1000.rot, 1e-6);
  EXPECT_LT(e1000.vel, 5e-6);
  EXPECT_LT(e1000.pos, 5e-6);
  // Second order: five times the rate, about 25 times smaller errors (at least 10).
  EXPECT_GT(e200.vel / e1000.vel, 10.0);
  EXPECT_GT(e200.pos / e1000.pos, 10.0);
  std::printf("200 Hz: rot %.3g rad vel %.3g m/s pos %.3g m; 1000 Hz: %.3g %.3g %.3g\n", e200.rot,
              e200.vel, e200.pos, e1000.rot, e1000.vel, e1000.pos);
}

TEST(Preintegration, DeltasOnlyModeGivesTheSameDeltas) {
  const AnalyticTrajectory traj;
  ImuBuffer buffer;
  for (const ImuSample& s : readings(traj, fromSeconds(1.0), fromSeconds(3.0), 5'000'000)) buffer.push(s);
  const Eigen::Vector3d ba(0.1, 0, -0.1), bg(0.01, 0, 0);
  const auto full = buffer.preintegrate(fromSeconds(1.2), fromSeconds(2.7), ImuNoise{}, ba, bg);
  const auto fast = buffer.preintegrate(fromSeconds(1.2), fromSeconds(2.7), ImuNoise{}, ba, bg, false);
  ASSERT_TRUE(full && fast);
  EXPECT_EQ(full->deltaP(), fast->deltaP());
  EXPECT_EQ(full->deltaV(), fast->deltaV());
  EXPECT_TRUE(full->deltaQ().coeffs() == fast->deltaQ().coeffs());
  EXPECT_TRUE(fast->covariance().isZero());
  EXPECT_FALSE(full->covariance().isZero());
}

TEST(Preintegration, EmptyIntervalIsIdentity) {
  Preintegration pre(ImuNoise{}, Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0, 0.01, 0));
  EXPECT_EQ(pre.deltaTime(), 0.0);
  EXPECT_TRUE(pre.deltaQ().isApprox(Eigen::Quaterniond::Identity()));
  EXPECT_TRUE(pre.covariance().isZero());
  EXPECT_TRUE(pre.jacobian().isIdentity());
}

TEST(Preintegration, BufferInterpolatesTheIntervalEnds) {
  const AnalyticTrajectory traj;
  ImuBuffer buffer;
  for (const ImuSample& s : readings(traj, fromSeconds(1.0), fromSeconds(4.0), 5'000'000)) {
    buffer.push(s);
  }
  // Ends between readings: the same deltas as readings of a 1 kHz stream cut at these ends,
  // up to the interpolation error of one 5 ms interval at each end.
  const Timestamp t0 = fromSeconds(2.0013), t1 = fromSeconds(3.0021);
  const auto pre = buffer.preintegrate(t0, t1, ImuNoise{}, Eigen::Vector3d::Zero(),
                                       Eigen::Vector3d::Zero());
  ASSERT_TRUE(pre.has_value());
  EXPECT_NEAR(pre->deltaTime(), 1.0008, 1e-12);
  const NavState j = pre->predict(traj.nav(2.0013));
  const NavState truth = traj.nav(3.0021);
  EXPECT_LT(angleBetween(j.q_w_b, truth.q_w_b), 2e-5);
  EXPECT_LT((j.v_w - truth.v_w).norm(), 2e-4);
  EXPECT_LT((j.p_w_b - truth.p_w_b).norm(), 2e-4);
  EXPECT_FALSE(buffer.preintegrate(fromSeconds(0.5), t1, ImuNoise{}, {}, {}).has_value());
  EXPECT_FALSE(buffer.preintegrate(t0, fromSeconds(4.1), ImuNoise{}, {}, {}).has_value());
  EXPECT_EQ(buffer.between(fromSeconds(2.0), fromSeconds(2.02)).size(), 5u);
}

class BiasCorrection : public ::testing::Test {
 protected:
  void SetUp() override {
    samples_ = readings(traj_, fromSeconds(5.0), fromSeconds(6.0), 5'000'000);
  }
  Preintegration at(const Eigen::Vector3d& ba, const Eigen::Vector3d& bg) const {
    return integrateAll(samples_, ImuNoise{}, ba, bg);
  }
  AnalyticTrajectory traj_;
  std::vector<ImuSample> samples_;
  const Eigen::Vector3d ba0_{0.05, -0.03, 0.02};
  const Eigen::Vector3d bg0_{0.002, -0.001, 0.003};
};

TEST_F(BiasCorrection, FirstOrderCorrectionMatchesReintegration) {
  const Preintegration pre = at(ba0_, bg0_);
  const Eigen::Vector3d dba(0.02, -0.015, 0.01), dbg(0.0015, 0.001, -0.002);
  const Preintegration again = at(ba0_ + dba, bg0_ + dbg);
  const Eigen::Quaterniond dq = pre.correctedDeltaQ(bg0_ + dbg);
  const Eigen::Vector3d dv = pre.correctedDeltaV(ba0_ + dba, bg0_ + dbg);
  const Eigen::Vector3d dp = pre.correctedDeltaP(ba0_ + dba, bg0_ + dbg);
  // How much the bias change moved the deltas, and how much of it the correction missed.
  const double moved_q = angleBetween(pre.deltaQ(), again.deltaQ());
  const double moved_v = (pre.deltaV() - again.deltaV()).norm();
  const double moved_p = (pre.deltaP() - again.deltaP()).norm();
  const double miss_q = angleBetween(dq, again.deltaQ());
  const double miss_v = (dv - again.deltaV()).norm();
  const double miss_p = (dp - again.deltaP()).norm();
  EXPECT_GT(moved_q, 1e-3);
  EXPECT_GT(moved_v, 1e-2);
  EXPECT_LT(miss_q, 1e-3 * moved_q + 1e-9);
  EXPECT_LT(miss_v, 2e-2 * moved_v);
  EXPECT_LT(miss_p, 2e-2 * moved_p);
  std::printf("bias correction: moved %.3g rad %.3g m/s %.3g m, missed %.3g %.3g %.3g\n", moved_q,
              moved_v, moved_p, miss_q, miss_v, miss_p);
  // Without correction the error is the whole move: the correction is what makes it small.
  EXPECT_GT(moved_v, 20.0 * miss_v);
}

TEST_F(BiasCorrection, BiasJacobiansMatchFiniteDifferences) {
  const Preintegration pre = at(ba0_, bg0_);
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
    const Preintegration pa = at(ba0_ + h * e, bg0_), ma = at(ba0_ - h * e, bg0_);
    const Preintegration pg = at(ba0_, bg0_ + h * e), mg = at(ba0_, bg0_ - h * e);
    const Eigen::Vector3d dv_dba = (pa.deltaV() - ma.deltaV()) / (2 * h);
    const Eigen::Vector3d dp_dba = (pa.deltaP() - ma.deltaP()) / (2 * h);
    const Eigen::Vector3d dv_dbg = (pg.deltaV() - mg.deltaV()) / (2 * h);
    const Eigen::Vector3d dp_dbg = (pg.deltaP() - mg.deltaP()) / (2 * h);
    // Right perturbation of the rotation delta: Log(ΔR(b)ᵀ ΔR(b + h e)) / h.
    const Eigen::Vector3d dq_dbg =
        (so3::log(mg.deltaQ().conjugate() * pg.deltaQ())) / (2 * h);
    EXPECT_LT((dv_dba - pre.dvDba().col(k)).norm(), 1e-6 * (1 + dv_dba.norm())) << k;
    EXPECT_LT((dp_dba - pre.dpDba().col(k)).norm(), 1e-6 * (1 + dp_dba.norm())) << k;
    EXPECT_LT((dv_dbg - pre.dvDbg().col(k)).norm(), 1e-5 * (1 + dv_dbg.norm())) << k;
    EXPECT_LT((dp_dbg - pre.dpDbg().col(k)).norm(), 1e-5 * (1 + dp_dbg.norm())) << k;
    EXPECT_LT((dq_dbg - pre.dqDbg().col(k)).norm(), 1e-6 * (1 + dq_dbg.norm())) << k;
  }
  // The Jacobians are not trivial: ∂Δv/∂b_a ≈ −Δt I on a short interval, here rotated.
  EXPECT_GT(pre.dvDba().norm(), 1.0);
  EXPECT_GT(pre.dpDbg().norm(), 0.01);
}

TEST_F(BiasCorrection, ReintegrationAtNewBiasesEqualsAFreshIntegration) {
  Preintegration pre = at(ba0_, bg0_);
  const Eigen::Vector3d ba1(0.3, 0.1, -0.2), bg1(0.02, -0.01, 0.0);
  pre.reintegrate(ba1, bg1);
  const Preintegration fresh = at(ba1, bg1);
  EXPECT_TRUE(pre.deltaQ().isApprox(fresh.deltaQ(), 1e-14));
  EXPECT_TRUE(pre.deltaV().isApprox(fresh.deltaV(), 1e-14));
  EXPECT_TRUE(pre.covariance().isApprox(fresh.covariance(), 1e-12));
  EXPECT_EQ(pre.biasAccel(), ba1);
}

TEST_F(BiasCorrection, ReintegrationTriggersBeyondTheThreshold) {
  const Preintegration pre = at(ba0_, bg0_);
  EXPECT_FALSE(pre.biasMovedBeyond(ba0_, bg0_, 0.05, 0.005));
  EXPECT_FALSE(pre.biasMovedBeyond(ba0_ + Eigen::Vector3d(0.049, -0.049, 0), bg0_, 0.05, 0.005));
  EXPECT_TRUE(pre.biasMovedBeyond(ba0_ + Eigen::Vector3d(0, 0, -0.051), bg0_, 0.05, 0.005));
  EXPECT_TRUE(pre.biasMovedBeyond(ba0_, bg0_ + Eigen::Vector3d(0.0051, 0, 0), 0.05, 0.005));
}

TEST(Preintegration, CovarianceGrowsAsTheContinuousModelSays) {
  // At rest and level, the rotation and velocity variances are σ² Δt and the bias parts σ_rw² Δt.
  ImuNoise noise;
  noise.gyroscope_noise_density = 1e-3;
  noise.accelerometer_noise_density = 1e-2;
  noise.gyroscope_random_walk = 1e-4;
  noise.accelerometer_random_walk = 1e-3;
  Preintegration pre(noise, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const Eigen::Vector3d f(0, 0, kGravity);
  for (int k = 0; k < 400; ++k) pre.integrate(0.005, Eigen::Vector3d::Zero(), f, Eigen::Vector3d::Zero(), f);
  const auto& P = pre.covariance();
  // Rotation: gyro white noise σ_g² Δt plus the gyro bias walk integrated, σ_bg² Δt³ / 3.
  EXPECT_NEAR(P(0, 0), 1e-6 * 2.0 + 1e-8 * 8.0 / 3.0, 2e-9);
  EXPECT_NEAR(P(12, 12), 1e-8 * 2.0, 1e-12);
  EXPECT_NEAR(P(9, 9), 1e-6 * 2.0, 1e-10);
  // Velocity along x: accel white noise σ_a² Δt, plus tilt errors times g (σ_g² g² Δt³ / 3)
  // plus the gyro bias walk (σ_bg² g² Δt⁵ / 20) and the accel bias walk (σ_ba² Δt³ / 3).
  const double T = 2.0, g = kGravity;
  const double expected = 1e-4 * T + 1e-6 * g * g * T * T * T / 3 + 1e-8 * g * g * std::pow(T, 5) / 20 +
                          1e-6 * T * T * T / 3;
  EXPECT_NEAR(P(3, 3), expected, 0.01 * expected);
}

TEST(Preintegration, PredictThroughOneMoreIntervalIsIntegrateThenPredictBitForBit) {
  const AnalyticTrajectory traj;
  const auto samples = readings(traj, fromSeconds(2.0), fromSeconds(2.5), 5'000'000);
  const Eigen::Vector3d ba(0.02, -0.01, 0.03), bg(0.001, 0.002, -0.003);
  // The state's biases off the linearisation point: the bias correction is part of the answer.
  const NavState s0 = traj.nav(2.0, ba + Eigen::Vector3d(0.01, 0, 0), bg);
  const ImuSample& a = samples[samples.size() - 2];
  const ImuSample& b = samples.back();
  for (const bool with_covariance : {false, true}) {
    SCOPED_TRACE(with_covariance ? "with covariance" : "deltas only");
    Preintegration pre(ImuNoise{}, ba, bg, with_covariance);
    for (std::size_t k = 1; k + 1 < samples.size(); ++k) {
      pre.integrate(toSeconds(samples[k].stamp - samples[k - 1].stamp), samples[k - 1].gyro_b,
                    samples[k - 1].accel_b, samples[k].gyro_b, samples[k].accel_b);
    }
    for (const double dt : {0.0, 1e-6, 0.0021, toSeconds(b.stamp - a.stamp)}) {
      Preintegration longer = pre;
      longer.integrate(dt, a.gyro_b, a.accel_b, b.gyro_b, b.accel_b);
      const NavState want = longer.predict(s0);
      const int intervals = pre.intervals();
      const NavState got = pre.predictThrough(s0, dt, a.gyro_b, a.accel_b, b.gyro_b, b.accel_b);
      EXPECT_EQ(pre.intervals(), intervals) << "the interval was added";
      EXPECT_EQ(got.p_w_b, want.p_w_b) << "dt = " << dt;
      EXPECT_EQ(got.v_w, want.v_w) << "dt = " << dt;
      EXPECT_EQ(got.q_w_b.coeffs(), want.q_w_b.coeffs()) << "dt = " << dt;
      EXPECT_EQ(got.bias_accel, want.bias_accel);
      EXPECT_EQ(got.bias_gyro, want.bias_gyro);
    }
  }
}

}  // namespace
}  // namespace vilog::imu
