// ImuPropagator::navStateAt keeps its pre-integration from the anchor and extends it as later
// times are asked (ImuBuffer::integrateBefore): every answer must be bit-identical to a fresh
// integration from the anchor (ImuBuffer::preintegrate + predict), whatever the order of the
// calls, and must follow the anchor when its stamp or biases change.
#include <vector>

#include <gtest/gtest.h>

#include "imu_buffer.h"
#include "imu_propagator.h"
#include "imu_test_util.h"
#include "state/state_registry.h"
#include "vilog/constants.h"
#include "vilog/state_names.h"

namespace vilog::imu {
namespace {

using testing::AnalyticTrajectory;

constexpr Timestamp kPeriod = 5'000'000;  // 200 Hz
constexpr Timestamp kStart = 1'000'000'123;

ImuNoise someNoise() {
  ImuNoise n;
  n.gyroscope_noise_density = 1.7e-4;
  n.accelerometer_noise_density = 2.0e-3;
  n.gyroscope_random_walk = 1.9e-5;
  n.accelerometer_random_walk = 3.0e-3;
  return n;
}

// The answer of the propagation before the cache: integrate [t0, t] afresh and predict.
NavSample reference(const ImuBuffer& buffer, Timestamp t0, const NavState& s0, Timestamp t) {
  const auto pre = buffer.preintegrate(t0, t, someNoise(), s0.bias_accel, s0.bias_gyro, false);
  EXPECT_TRUE(pre.has_value());
  const NavState s = pre->predict(s0);
  const auto reading = buffer.at(t);
  EXPECT_TRUE(reading.has_value());
  NavSample out;
  out.stamp = t;
  out.T_w_b = Pose(s.p_w_b, s.q_w_b);
  out.v_w = s.v_w;
  out.omega_b = reading->gyro_b - s.bias_gyro;
  out.acc_w = s.q_w_b * (reading->accel_b - s.bias_accel) - Eigen::Vector3d(0, 0, kGravity);
  out.bias_accel = s.bias_accel;
  out.bias_gyro = s.bias_gyro;
  return out;
}

// Bitwise equality of every field (EXPECT_EQ on doubles: exact).
void expectIdentical(const NavSample& a, const NavSample& b, Timestamp t) {
  SCOPED_TRACE("t = " + std::to_string(t));
  EXPECT_EQ(a.stamp, b.stamp);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(a.T_w_b.p[k], b.T_w_b.p[k]);
    EXPECT_EQ(a.v_w[k], b.v_w[k]);
    EXPECT_EQ(a.omega_b[k], b.omega_b[k]);
    EXPECT_EQ(a.acc_w[k], b.acc_w[k]);
    EXPECT_EQ(a.bias_accel[k], b.bias_accel[k]);
    EXPECT_EQ(a.bias_gyro[k], b.bias_gyro[k]);
  }
  EXPECT_EQ(a.T_w_b.q.coeffs(), b.T_w_b.q.coeffs());
}

class ImuPropagatorCache : public ::testing::Test {
 protected:
  void SetUp() override {
    propagator_.setNoise(someNoise());
    for (Timestamp t = kStart; t <= kStart + 2'000'000'000; t += kPeriod) {
      propagator_.buffer().push(trajectory_.reading(t));
    }
    initial_ = trajectory_.nav(toSeconds(kStart), Eigen::Vector3d(0.02, -0.01, 0.03),
                               Eigen::Vector3d(0.001, 0.002, -0.003));
    propagator_.setInitialState(kStart, initial_);
  }

  AnalyticTrajectory trajectory_;
  ImuPropagator propagator_;
  NavState initial_;
};

TEST_F(ImuPropagatorCache, IncreasingTimesMatchAFreshIntegrationBitForBit) {
  // Between readings, on readings, the same time twice, from the anchor itself.
  const std::vector<Timestamp> times = {kStart,
                                        kStart + 1'234'567,
                                        kStart + 20'000'000,
                                        kStart + 20'000'000,
                                        kStart + 37'500'001,
                                        kStart + 400'000'000,
                                        kStart + 400'000'007,
                                        kStart + 1'999'999'999};
  for (Timestamp t : times) {
    NavSample got;
    ASSERT_TRUE(propagator_.navStateAt(t, got));
    expectIdentical(got, reference(propagator_.buffer(), kStart, initial_, t), t);
  }
}

TEST_F(ImuPropagatorCache, AnEarlierTimeAfterALaterOneIsStillExact) {
  NavSample got;
  ASSERT_TRUE(propagator_.navStateAt(kStart + 900'000'000, got));
  for (Timestamp t : {kStart + 300'000'003, kStart + 899'999'999, kStart + 1'500'000'000}) {
    ASSERT_TRUE(propagator_.navStateAt(t, got));
    expectIdentical(got, reference(propagator_.buffer(), kStart, initial_, t), t);
  }
}

TEST_F(ImuPropagatorCache, FollowsTheAnchorKeyframeAndItsBiases) {
  kernel::StateRegistryImpl registry;
  propagator_.setStates(&registry);
  NavSample got;
  ASSERT_TRUE(propagator_.navStateAt(kStart + 700'000'000, got));  // from the initial state

  // A keyframe at 0.5 s (not on a reading) with its own estimate becomes the anchor.
  const Timestamp kf_stamp = kStart + 500'000'017;
  NavState kf = trajectory_.nav(toSeconds(kf_stamp), Eigen::Vector3d(-0.03, 0.01, 0.0),
                                Eigen::Vector3d(0.0, -0.001, 0.002));
  auto put = [&](const NavState& s) {
    double pose[7] = {s.p_w_b.x(), s.p_w_b.y(), s.p_w_b.z(), s.q_w_b.x(),
                      s.q_w_b.y(), s.q_w_b.z(), s.q_w_b.w()};
    double sb[9];
    for (int k = 0; k < 3; ++k) {
      sb[k] = s.v_w[k];
      sb[3 + k] = s.bias_accel[k];
      sb[6 + k] = s.bias_gyro[k];
    }
    const std::string pn = state_names::navPose(1), sn = state_names::navSpeedBias(1);
    if (registry.contains(pn)) {
      std::copy(pose, pose + 7, registry.find(pn));
      std::copy(sb, sb + 9, registry.find(sn));
    } else {
      registry.create(pn, ManifoldKind::kPose, 0, pose, "kernel", 1);
      registry.create(sn, ManifoldKind::kEuclidean, 9, sb, "kernel", 1);
    }
  };
  put(kf);
  propagator_.addKeyframe(KeyframeInfo{1, kf_stamp});
  const NavState kf_read = *propagator_.keyframeState(1);  // as the propagator reads it
  ASSERT_TRUE(propagator_.navStateAt(kStart + 800'000'000, got));
  expectIdentical(got, reference(propagator_.buffer(), kf_stamp, kf_read, kStart + 800'000'000),
                  kStart + 800'000'000);

  // A solve moves the keyframe's pose and velocity only: the deltas are reused, the new
  // estimate applied.
  kf.p_w_b += Eigen::Vector3d(0.1, -0.2, 0.05);
  kf.v_w += Eigen::Vector3d(0.01, 0.02, -0.03);
  put(kf);
  const NavState moved = *propagator_.keyframeState(1);
  ASSERT_TRUE(propagator_.navStateAt(kStart + 900'000'000, got));
  expectIdentical(got, reference(propagator_.buffer(), kf_stamp, moved, kStart + 900'000'000),
                  kStart + 900'000'000);

  // ... and its biases: the deltas are integrated again at the new ones.
  kf.bias_gyro += Eigen::Vector3d(0.004, 0.0, -0.002);
  put(kf);
  const NavState rebiased = *propagator_.keyframeState(1);
  ASSERT_TRUE(propagator_.navStateAt(kStart + 950'000'000, got));
  const NavSample expected =
      reference(propagator_.buffer(), kf_stamp, rebiased, kStart + 950'000'000);
  expectIdentical(got, expected, kStart + 950'000'000);
  // (and the change is visible: the stale deltas would give another attitude)
  const NavSample stale = reference(propagator_.buffer(), kf_stamp, moved, kStart + 950'000'000);
  EXPECT_NE(stale.T_w_b.q.coeffs(), expected.T_w_b.q.coeffs());

  // Before the keyframe, the initial state is the anchor again.
  ASSERT_TRUE(propagator_.navStateAt(kStart + 400'000'000, got));
  expectIdentical(got, reference(propagator_.buffer(), kStart, initial_, kStart + 400'000'000),
                  kStart + 400'000'000);
}

TEST_F(ImuPropagatorCache, ReadingsDroppedBeforeTheAnchorChangeNothingAndLateOnesAreUsed) {
  NavSample got;
  ASSERT_TRUE(propagator_.navStateAt(kStart + 600'000'000, got));
  propagator_.buffer().dropBefore(kStart);  // keeps the reading at the anchor
  for (Timestamp t = kStart + 2'000'000'000 + kPeriod; t <= kStart + 2'100'000'000; t += kPeriod) {
    propagator_.buffer().push(trajectory_.reading(t));
  }
  for (Timestamp t : {kStart + 1'000'000'001, kStart + 2'050'000'000, kStart + 2'100'000'000}) {
    ASSERT_TRUE(propagator_.navStateAt(t, got));
    expectIdentical(got, reference(propagator_.buffer(), kStart, initial_, t), t);
  }
  // Past the newest reading: no answer, as before.
  EXPECT_FALSE(propagator_.navStateAt(kStart + 2'100'000'001, got));
}

TEST_F(ImuPropagatorCache, ABufferWhoseReadingsWereReplacedIsIntegratedAfresh) {
  NavSample got;
  ASSERT_TRUE(propagator_.navStateAt(kStart + 600'000'000, got));
  // The same stamps, other values (a re-initialised plugin refilling its buffer, say).
  ImuBuffer other;
  for (const ImuSample& s : propagator_.buffer().samples()) {
    ImuSample changed = s;
    changed.gyro_b += Eigen::Vector3d(0.01, -0.02, 0.005);
    other.push(changed);
  }
  propagator_.buffer() = other;
  const Timestamp t = kStart + 700'000'003;
  ASSERT_TRUE(propagator_.navStateAt(t, got));
  expectIdentical(got, reference(propagator_.buffer(), kStart, initial_, t), t);
}

}  // namespace
}  // namespace vilog::imu
