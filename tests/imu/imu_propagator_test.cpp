// ImuPropagator::navStateAt keeps its pre-integration from the anchor and extends it as later
// times are asked (ImuBuffer::integrateBefore): every answer must be bit-identical to a fresh
// integration from the anchor (ImuBuffer::preintegrate + predict), whatever the order of the
// calls, and must follow the anchor when its stamp or biases change. navStatesAt (a sweep's
// column times in one pass) must give navStateAt's answers bit for bit, switch anchors at the
// keyframes, stop where navStateAt would refuse, and leave the cache correct; coveredUntil says
// how far the answers reach.
#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "imu_buffer.h"
#include "imu_propagator.h"
#include "imu_test_util.h"
#include "nav_state_blocks.h"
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
  auto put = [&](const NavState& s) { testing::putState(registry, 1, s); };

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

// ---------------------------------------------------------------- many stamps in one call

// A window of several keyframes over the moving trajectory: estimates off the truth, each with
// biases of its own, at stamps between readings and on one; and one keyframe the plugin was
// told of whose blocks do not exist yet (the propagation passes over it).
class ImuPropagatorSweep : public ImuPropagatorCache {
 protected:
  void SetUp() override {
    ImuPropagatorCache::SetUp();
    propagator_.setStates(&registry_);
    for (const auto& [id, stamp] : keyframes_) {
      if (id == kNoBlocks) {
        propagator_.addKeyframe(KeyframeInfo{id, stamp});
        continue;
      }
      const double k = static_cast<double>(id);
      NavState s = trajectory_.nav(toSeconds(stamp), Eigen::Vector3d(0.01 * k, -0.02, 0.005 * k),
                                   Eigen::Vector3d(-0.001, 0.0005 * k, 0.002));
      s.p_w_b += Eigen::Vector3d(0.05 * k, -0.03, 0.02);
      s.v_w += Eigen::Vector3d(0.01, 0.02 * k, -0.01);
      put(id, s);
      propagator_.addKeyframe(KeyframeInfo{id, stamp});
    }
  }

  void put(KeyframeId id, const NavState& s) { testing::putState(registry_, id, s); }


  // The answer before any cache: a fresh integration from the anchor navStateAt uses.
  NavSample expected(Timestamp t) const {
    Timestamp t0 = 0;
    NavState s0;
    EXPECT_TRUE(propagator_.anchorFor(t, t0, s0));
    return reference(propagator_.buffer(), t0, s0, t);
  }

  // `count` column times uniformly spread over [t, t + span] (integer ns, as a sweep has them).
  static std::vector<Timestamp> columns(Timestamp t, Timestamp span, int count) {
    std::vector<Timestamp> out;
    for (int i = 0; i < count; ++i) out.push_back(t + (span * i) / (count - 1));
    return out;
  }

  static constexpr KeyframeId kNoBlocks = 4;
  const std::vector<std::pair<KeyframeId, Timestamp>> keyframes_ = {
      {1, kStart + 300'000'017},  // between readings
      {2, kStart + 600'000'000},  // on a reading
      {3, kStart + 900'003'001},
      {kNoBlocks, kStart + 1'050'000'000},
      {5, kStart + 1'200'000'100}};
  kernel::StateRegistryImpl registry_;
};

// Times of every kind: from the initial state up to keyframe 1 and across it, on readings,
// between them, repeated, exactly at keyframe stamps, across the block-less keyframe, up to the
// newest reading.
std::vector<Timestamp> mixedStamps() {
  std::vector<Timestamp> t = {kStart,                kStart + 5'000'000,     kStart + 5'000'000,
                              kStart + 7'654'321,    kStart + 300'000'017,   kStart + 300'000'017,
                              kStart + 600'000'000,  kStart + 600'000'001,   kStart + 900'003'000,
                              kStart + 900'003'001,  kStart + 1'049'999'999, kStart + 1'050'000'000,
                              kStart + 1'100'000'000, kStart + 1'200'000'100, kStart + 1'999'999'999,
                              kStart + 2'000'000'000, kStart + 2'000'000'000};
  for (Timestamp x = kStart + 250'000'000; x <= kStart + 350'000'000; x += 97'751) t.push_back(x);
  for (Timestamp x = kStart + 1'040'000'000; x <= kStart + 1'210'000'000; x += 5'000'000) {
    t.push_back(x);  // on readings
  }
  std::sort(t.begin(), t.end());
  return t;
}

TEST_F(ImuPropagatorSweep, EachStampIsNavStateAtsAnswerBitForBit) {
  for (const std::vector<Timestamp>& stamps :
       {columns(kStart + 250'000'000, 100'000'000, 1024),    // a sweep across keyframe 1
        columns(kStart + 1'000'000'000, 100'000'000, 1024),  // across the block-less one
        mixedStamps()}) {
    std::vector<NavSample> got(stamps.size());
    ASSERT_EQ(propagator_.navStatesAt(stamps.data(), stamps.size(), got.data()), stamps.size());
    // The SDK's default (navStateAt stamp by stamp) as the contract states it.
    std::vector<NavSample> one_by_one(stamps.size());
    ASSERT_EQ(propagator_.ImuPropagation::navStatesAt(stamps.data(), stamps.size(),
                                                      one_by_one.data()),
              stamps.size());
    for (std::size_t i = 0; i < stamps.size(); ++i) {
      expectIdentical(got[i], expected(stamps[i]), stamps[i]);
      expectIdentical(got[i], one_by_one[i], stamps[i]);
      if (::testing::Test::HasFailure()) return;
    }
  }
}

TEST_F(ImuPropagatorSweep, TheAnchorSwitchesAtEachKeyframeWithBlocks) {
  // Just before keyframe 2 the pose comes from keyframe 1's estimate, at keyframe 2 from its
  // own (off the truth by 0.1 m east): the propagation steps there.
  const std::vector<Timestamp> stamps = {kStart + 599'999'999, kStart + 600'000'000,
                                         kStart + 1'050'000'001};
  std::vector<NavSample> got(stamps.size());
  ASSERT_EQ(propagator_.navStatesAt(stamps.data(), stamps.size(), got.data()), 3u);
  const NavState kf2 = *propagator_.keyframeState(2), kf3 = *propagator_.keyframeState(3);
  EXPECT_EQ(got[1].T_w_b.p, kf2.p_w_b);
  EXPECT_EQ(got[1].bias_gyro, kf2.bias_gyro);
  EXPECT_NE(got[0].bias_gyro, kf2.bias_gyro);
  EXPECT_GT((got[1].T_w_b.p - got[0].T_w_b.p).norm(), 0.01);
  // Past the block-less keyframe 4: still from keyframe 3.
  EXPECT_EQ(got[2].bias_gyro, kf3.bias_gyro);
}

TEST_F(ImuPropagatorSweep, StopsAtTheFirstStampNavStateAtRefuses) {
  const Timestamp newest = propagator_.coveredUntil();
  ASSERT_EQ(newest, kStart + 2'000'000'000);
  NavSample untouched;
  untouched.stamp = -1;
  auto run = [&](const std::vector<Timestamp>& stamps) {
    std::vector<NavSample> out(stamps.size(), untouched);
    const std::size_t n = propagator_.navStatesAt(stamps.data(), stamps.size(), out.data());
    for (std::size_t i = 0; i < stamps.size(); ++i) {
      if (i < n) {
        expectIdentical(out[i], expected(stamps[i]), stamps[i]);
      } else {
        EXPECT_EQ(out[i].stamp, -1) << "out[" << i << "] written past the answered stamps";
      }
    }
    return n;
  };
  // Past the newest reading: the answers end there (the newest reading itself is answered).
  EXPECT_EQ(run({kStart + 1'900'000'000, newest, newest + 1, newest + 2}), 2u);
  // A stamp that goes back ends the pass too, even when navStateAt would answer it.
  EXPECT_EQ(run({kStart + 700'000'000, kStart + 800'000'000, kStart + 799'999'999,
                 kStart + 900'000'000}),
            2u);
  // Before the initial state (and no keyframe): nothing.
  EXPECT_EQ(run({kStart - 1, kStart}), 0u);
  EXPECT_EQ(run({}), 0u);
  // Not initialised: nothing, as navStateAt.
  ImuPropagator empty;
  empty.buffer() = propagator_.buffer();
  const Timestamp t = kStart + 100'000'000;
  NavSample out = untouched;
  EXPECT_EQ(empty.navStatesAt(&t, 1, &out), 0u);
  EXPECT_EQ(out.stamp, -1);
}

TEST_F(ImuPropagatorSweep, TheCacheStaysExactAcrossInterleavedCalls) {
  // Single calls and sweeps in the order a run makes them: the kernel's schedule at the newest
  // reading, a de-skew of an older sweep (before what the cache holds), GNSS fixes, the next
  // sweep, a solve that moves keyframe 5's pose and biases, and so on.
  NavSample one;
  auto single = [&](Timestamp t) {
    ASSERT_TRUE(propagator_.navStateAt(t, one));
    expectIdentical(one, expected(t), t);
  };
  auto sweep = [&](Timestamp t) {
    const std::vector<Timestamp> stamps = columns(t, 100'000'000, 1024);
    std::vector<NavSample> got(stamps.size());
    ASSERT_EQ(propagator_.navStatesAt(stamps.data(), stamps.size(), got.data()), stamps.size());
    for (std::size_t i = 0; i < stamps.size(); i += 7) {
      expectIdentical(got[i], expected(stamps[i]), stamps[i]);
    }
    expectIdentical(got.back(), expected(stamps.back()), stamps.back());
  };
  single(kStart + 1'500'000'000);
  sweep(kStart + 1'250'000'003);  // keyframe 5's anchor, before the cache's reach
  single(kStart + 1'500'000'001);
  single(kStart + 1'600'000'000);
  sweep(kStart + 1'550'000'000);  // starts before the cache's reach, ends after it
  single(kStart + 1'640'000'000);
  single(kStart + 1'700'000'000);
  sweep(kStart + 1'700'000'000);  // from where the cache is
  single(kStart + 1'650'000'000);
  single(kStart + 1'850'000'000);
  sweep(kStart + 1'150'000'000);  // across keyframe 5: the cache is rebuilt for each anchor
  single(kStart + 1'860'000'000);
  NavState kf5 = *propagator_.keyframeState(5);
  kf5.p_w_b += Eigen::Vector3d(0.2, 0.1, -0.1);
  kf5.bias_accel += Eigen::Vector3d(0.01, 0.0, -0.02);
  put(5, kf5);
  sweep(kStart + 1'800'000'000);
  single(kStart + 1'900'000'000);
  single(kStart + 1'200'000'100);
  sweep(kStart + 1'900'000'000);
  single(kStart + 2'000'000'000);
}

TEST_F(ImuPropagatorSweep, CoveredUntilIsTheNewestReadingOnceInitialised) {
  ImuPropagator fresh;
  EXPECT_EQ(fresh.coveredUntil(), kTimestampMin) << "no data";
  fresh.buffer() = propagator_.buffer();
  EXPECT_EQ(fresh.coveredUntil(), kTimestampMin) << "data, but no initial state";
  fresh.setInitialState(kStart, initial_);
  EXPECT_EQ(fresh.coveredUntil(), kStart + 2'000'000'000);
  // What it promises: an answer at coveredUntil(), none after it.
  NavSample out;
  EXPECT_TRUE(fresh.navStateAt(fresh.coveredUntil(), out));
  EXPECT_FALSE(fresh.navStateAt(fresh.coveredUntil() + 1, out));
  // It follows the readings appended, and not the ones dropped from the front.
  fresh.buffer().push(trajectory_.reading(kStart + 2'000'000'000 + kPeriod));
  EXPECT_EQ(fresh.coveredUntil(), kStart + 2'000'000'000 + kPeriod);
  fresh.buffer().dropBefore(kStart + 1'000'000'000);
  EXPECT_EQ(fresh.coveredUntil(), kStart + 2'000'000'000 + kPeriod);
  // It is the upper end only: an anchor whose readings were dropped gives no answer. The
  // plugin drops readings only before its oldest keyframe, which anchors what follows it.
  EXPECT_FALSE(fresh.navStateAt(fresh.coveredUntil(), out)) << "the initial state's readings";
  fresh.setStates(&registry_);
  fresh.addKeyframe(KeyframeInfo{5, keyframes_.back().second});
  EXPECT_TRUE(fresh.navStateAt(fresh.coveredUntil(), out));
}

}  // namespace
}  // namespace vilog::imu
