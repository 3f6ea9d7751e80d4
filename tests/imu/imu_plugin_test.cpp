// The `imu` plugin: parameters through the conformance kit, reading validation, the static
// start detection (and the error without one), the ImuPropagation service, and the factor
// protocol of docs/estimator_protocol.md item 6 (consecutive pairs, splitting, the prior,
// re-integration, marginalisation).
#include <map>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "imu_plugin.h"
#include "zero_rotation_factor.h"
#include "zero_velocity_factor.h"
#include "imu_test_util.h"
#include "nav_state_blocks.h"
#include "state/state_registry.h"
#include "vilog/conformance/parameter_checks.h"
#include "vilog/errors.h"
#include "vilog/state_names.h"

namespace vilog::imu {
namespace {

using testing::AnalyticTrajectory;

class RecordingLogger final : public Logger {
 public:
  void log(LogLevel level, const std::string& message) const override {
    messages.emplace_back(level, message);
  }
  bool has(const std::string& text) const {
    for (const auto& m : messages) {
      if (m.second.find(text) != std::string::npos) return true;
    }
    return false;
  }
  mutable std::vector<std::pair<LogLevel, std::string>> messages;
};

class FakeServices final : public ServiceRegistry {
 public:
  void offer(const std::string& name, std::shared_ptr<Service> service) override {
    if (!services.emplace(name, std::move(service)).second) throw std::invalid_argument(name);
  }
  std::shared_ptr<Service> find(const std::string& name) const override {
    auto it = services.find(name);
    return it == services.end() ? nullptr : it->second;
  }
  std::map<std::string, std::shared_ptr<Service>> services;
};

class FakeGraph final : public GraphAccess {
 public:
  KeyframeId requestNavState(Timestamp, Timestamp) override { return kNoKeyframe; }
  std::vector<KeyframeInfo> keyframes() const override { return {}; }
  std::optional<KeyframeInfo> keyframe(KeyframeId) const override { return std::nullopt; }
  bool isActive(FactorId id) const override { return inactive.count(id) == 0; }
  bool isDegraded(const std::string&, KeyframeId) const override { return false; }
  WorldFrame worldFrame() const override { return {}; }
  bool transformWorld(const Pose&, const GeodeticPoint&) override { return false; }
  bool declareWorldEnu(const GeodeticPoint&) override { return false; }
  std::set<FactorId> inactive;
};

class FakeBatch final : public WindowBatch {
 public:
  FactorId add(std::shared_ptr<const Factor> factor) override {
    added.emplace_back(next, factor);
    return next++;
  }
  void retire(FactorId id) override { retired.push_back(id); }
  std::vector<std::pair<FactorId, std::shared_ptr<const Factor>>> added;
  std::vector<FactorId> retired;
  FactorId next = 100;
};

class FakeMarginalization final : public MarginalizationBatch {
 public:
  explicit FakeMarginalization(KeyframeId k) : k_(k) {}
  KeyframeId leaving() const override { return k_; }
  void marginalize(const std::string& block) override { named.push_back(block); }
  void reanchor(const std::string& block, KeyframeId) override { named.push_back(block); }
  WindowBatch& changes() override { return changes_; }
  std::vector<std::string> named;
  FakeBatch changes_;

 private:
  KeyframeId k_;
};

// A plugin configured from YAML and initialised on fakes.
class PluginFixture : public ::testing::Test {
 protected:
  void make(const std::string& yaml) {
    plugin_ = std::make_unique<ImuPlugin>();
    const YAML::Node params =
        validateParameters(YAML::Load(yaml), plugin_->parameters(), "sensors.imu0");
    PluginContext pc{"imu0", "sensors.imu0", "", &log_};
    plugin_->configure(params, pc);
    SensorContext sc{"imu0", &registry_, &graph_, &services_, &log_};
    plugin_->initialize(sc);
  }
  void feed(const std::vector<ImuSample>& samples) {
    for (const ImuSample& s : samples) plugin_->consume(MeasurementData(s));
  }
  // Creates the nav blocks of keyframe k at `state` (as the kernel does) and tells the plugin.
  void keyframe(KeyframeId k, Timestamp t, const NavState& s) {
    testing::putState(registry_, k, s);
    plugin_->onKeyframe({k, t});
  }
  std::string initialStateYaml(const NavState& s) const {
    std::ostringstream y;
    y.precision(17);
    y << "{initial_state: {p: [" << s.p_w_b.x() << ", " << s.p_w_b.y() << ", " << s.p_w_b.z()
      << "], q: [" << s.q_w_b.x() << ", " << s.q_w_b.y() << ", " << s.q_w_b.z() << ", "
      << s.q_w_b.w() << "], v: [" << s.v_w.x() << ", " << s.v_w.y() << ", " << s.v_w.z()
      << "]}}";
    return y.str();
  }

  RecordingLogger log_;
  kernel::StateRegistryImpl registry_;
  FakeGraph graph_;
  FakeServices services_;
  std::unique_ptr<ImuPlugin> plugin_;
  AnalyticTrajectory traj_;
};

// ---------------------------------------------------------------- parameters

TEST(ImuPluginParameters, PassTheConformanceKit) {
  conformance::ParameterCheckOptions options;
  options.config_path = "sensors.imu0";
  options.instance = "imu0";
  options.configure_must_check_values = true;
  conformance::Report report;
  const YAML::Node validated =
      conformance::checkParameters([] { return std::make_shared<ImuPlugin>(); }, options, report);
  EXPECT_TRUE(report.allPassed()) << report.format();
  EXPECT_EQ(report.outcomeOf("parameters.out_of_range"), conformance::Outcome::kPass)
      << report.format();
  EXPECT_TRUE(validated.IsMap());
}

TEST(ImuPluginParameters, NoiseMustBeStrictlyPositive) {
  ImuPlugin plugin;
  PluginContext pc{"imu0", "sensors.imu0", "", nullptr};
  try {
    validateParameters(YAML::Load("{noise: {gyroscope_noise_density: 0}}"), plugin.parameters(),
                       "sensors.imu0");
    FAIL() << "zero noise accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.keyPath(), "sensors.imu0.noise.gyroscope_noise_density");
  }
  // configure() itself refuses it too (a node that bypassed validation).
  try {
    plugin.configure(YAML::Load("{noise: {accelerometer_random_walk: -1e-3}}"), pc);
    FAIL() << "negative random walk accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.keyPath(), "sensors.imu0.noise.accelerometer_random_walk");
  }
  // Kalibr-style names and units are read as given.
  const YAML::Node ok = validateParameters(
      YAML::Load("{rate_hz: 200, noise: {gyroscope_noise_density: 1.6968e-4, "
                 "accelerometer_noise_density: 2.0e-3, gyroscope_random_walk: 1.9393e-5, "
                 "accelerometer_random_walk: 3.0e-3}}"),
      plugin.parameters(), "sensors.imu0");
  plugin.configure(ok, pc);
  EXPECT_DOUBLE_EQ(plugin.options().noise.gyroscope_noise_density, 1.6968e-4);
  EXPECT_DOUBLE_EQ(plugin.options().noise.accelerometer_random_walk, 3.0e-3);
  EXPECT_DOUBLE_EQ(*plugin.options().rate_hz, 200.0);
  EXPECT_FALSE(plugin.options().initial_state.has_value());
}

TEST(ImuPluginParameters, InitialStateNeedsAUnitQuaternion) {
  ImuPlugin plugin;
  PluginContext pc{"imu0", "sensors.imu0", "", nullptr};
  const YAML::Node params = validateParameters(YAML::Load("{initial_state: {q: [0, 0, 0, 2]}}"),
                                               plugin.parameters(), "sensors.imu0");
  try {
    plugin.configure(params, pc);
    FAIL() << "non-unit quaternion accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.keyPath(), "sensors.imu0.initial_state.q");
  }
  EXPECT_THROW(validateParameters(YAML::Load("{initial_state: {q: [0, 0, 1]}}"),
                                  plugin.parameters(), "sensors.imu0"),
               ConfigError);
  // q defaults to the identity.
  plugin.configure(validateParameters(YAML::Load("{initial_state: {p: [1, 2, 3]}}"),
                                      plugin.parameters(), "sensors.imu0"),
                   pc);
  ASSERT_TRUE(plugin.options().initial_state.has_value());
  EXPECT_TRUE(plugin.options().initial_state->q_w_b.isApprox(Eigen::Quaterniond::Identity()));
}

// ---------------------------------------------------------------- readings

TEST_F(PluginFixture, BadReadingsAreDroppedWithTheirStamp) {
  make("{initial_state: {q: [1, 0, 0, 0]}}");
  EXPECT_EQ(plugin_->readyUntil(), std::numeric_limits<Timestamp>::min());
  ImuSample good = traj_.reading(fromSeconds(1.0));
  plugin_->consume(good);
  ImuSample nan = traj_.reading(fromSeconds(1.005));
  nan.gyro_b.y() = std::numeric_limits<double>::quiet_NaN();
  plugin_->consume(nan);
  EXPECT_TRUE(log_.has("1.005000000")) << "NaN reading not reported with its stamp";
  plugin_->consume(traj_.reading(fromSeconds(0.995)));
  EXPECT_TRUE(log_.has("0.995000000"));
  plugin_->consume(good);  // the same stamp again
  EXPECT_EQ(plugin_->readyUntil(), fromSeconds(1.0));
  EXPECT_EQ(plugin_->propagator()->buffer().size(), 1u);
  plugin_->consume(traj_.reading(fromSeconds(1.005)));
  EXPECT_EQ(plugin_->readyUntil(), fromSeconds(1.005));
}

// ---------------------------------------------------------------- initialisation

// A static, tilted, upside-down start (front-right-down body, slightly rolled and pitched) with
// ADIS16465-like noise and a gyro bias, then motion.
std::vector<ImuSample> staticStart(double static_s, const Eigen::Matrix3d& R_w_b,
                                   const Eigen::Vector3d& bg, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto gauss = [&] { return Eigen::Vector3d(n01(rng), n01(rng), n01(rng)); };
  const ImuNoise noise;
  const double dt = 0.005;
  std::vector<ImuSample> out;
  for (int k = 0; k * dt < static_s + 3.0; ++k) {
    const double t = k * dt;
    ImuSample s;
    s.stamp = fromSeconds(100.0) + static_cast<Timestamp>(k) * 5'000'000;
    s.gyro_b = bg + noise.gyroscope_noise_density / std::sqrt(dt) * gauss();
    s.accel_b = R_w_b.transpose() * Eigen::Vector3d(0, 0, kGravity) +
                noise.accelerometer_noise_density / std::sqrt(dt) * gauss();
    if (t > static_s) {  // a shaking start of motion
      s.gyro_b += Eigen::Vector3d(0.3, -0.2, 0.5) * std::sin(6.0 * (t - static_s));
      s.accel_b += Eigen::Vector3d(1.0, 0.5, -0.8) * std::sin(9.0 * (t - static_s));
    }
    out.push_back(s);
  }
  return out;
}

TEST_F(PluginFixture, DetectsAStaticStart) {
  make("{static_init: {min_duration_s: 1.0}}");
  const Eigen::Matrix3d R_true = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(0.04, Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(M_PI - 0.03, Eigen::Vector3d::UnitX()))
                                     .toRotationMatrix();
  const Eigen::Vector3d bg(0.002, -0.001, 0.0005);
  const auto samples = staticStart(2.0, R_true, bg, 7);
  NavSample nav;
  for (const ImuSample& s : samples) {
    plugin_->consume(s);
    if (!plugin_->propagator()->initialized()) {
      EXPECT_FALSE(plugin_->propagator()->navStateAt(s.stamp, nav)) << "before initialisation";
    }
  }
  const auto& prop = *plugin_->propagator();
  ASSERT_TRUE(prop.initialized());
  // The first 1 s window is static: initialised 1 s after the first reading.
  EXPECT_EQ(prop.initialStamp(), fromSeconds(101.0));
  const NavState& s0 = prop.initialState();
  // The mean of 1 s of readings: σ_g/√T = 4.4e-5 rad/s per axis; within 4 σ.
  EXPECT_LT((s0.bias_gyro - bg).cwiseAbs().maxCoeff(), 4 * 4.36e-5);
  EXPECT_TRUE(s0.bias_accel.isZero());
  EXPECT_TRUE(s0.v_w.isZero());
  // Roll and pitch from gravity: the up axis in b agrees; yaw is 0 by convention.
  const Eigen::Vector3d up_true = R_true.transpose().col(2);
  const Eigen::Vector3d up_est = s0.q_w_b.toRotationMatrix().transpose().col(2);
  EXPECT_LT(std::acos(std::min(1.0, up_true.dot(up_est))), 1e-3);
  EXPECT_NEAR(so3::yawPitchRoll(s0.q_w_b.toRotationMatrix())[0], 0.0, 1e-9);
  EXPECT_TRUE(log_.has("static start detected"));
  // The service answers from the initial state at the end of the static period.
  ASSERT_TRUE(prop.navStateAt(fromSeconds(101.5), nav));
  EXPECT_LT(nav.v_w.norm(), 5e-3);
  EXPECT_LT(nav.T_w_b.p.norm(), 5e-3);
  EXPECT_EQ(nav.bias_gyro, s0.bias_gyro);
  EXPECT_FALSE(prop.navStateAt(fromSeconds(100.5), nav)) << "before the initial state";
}

// How far the service answers (coveredUntil) against how far the plugin's data is complete
// (readyUntil): during the static start the readings are consumed (readyUntil follows them) but
// nothing can be propagated yet; from the initial state on, both are the newest reading, and
// navStateAt answers exactly up to it.
TEST_F(PluginFixture, CoveredUntilWaitsForTheInitialStateThenFollowsTheReadings) {
  make("{static_init: {min_duration_s: 1.0}}");
  const auto service = services_.get<ImuPropagation>();
  ASSERT_NE(service, nullptr);
  EXPECT_EQ(service->coveredUntil(), kTimestampMin) << "no data";
  const auto samples = staticStart(2.0, Eigen::Matrix3d(Eigen::Vector3d(1, -1, -1).asDiagonal()),
                                   Eigen::Vector3d(0.002, -0.001, 0.0005), 11);
  NavSample nav;
  std::size_t k = 0;
  for (; k < samples.size() && !plugin_->propagator()->initialized(); ++k) {
    plugin_->consume(samples[k]);
    EXPECT_EQ(plugin_->readyUntil(), samples[k].stamp);
    if (!plugin_->propagator()->initialized()) {
      ASSERT_EQ(service->coveredUntil(), kTimestampMin) << "before the initial state";
    }
  }
  ASSERT_TRUE(plugin_->propagator()->initialized());
  // Initialised by the reading that closed the static window, at its stamp.
  EXPECT_EQ(plugin_->propagator()->initialStamp(), samples[k - 1].stamp);
  EXPECT_EQ(service->coveredUntil(), samples[k - 1].stamp);
  EXPECT_TRUE(service->navStateAt(service->coveredUntil(), nav));
  for (const std::size_t end = k + 50; k < end; ++k) {
    plugin_->consume(samples[k]);
    ASSERT_EQ(service->coveredUntil(), samples[k].stamp);
    ASSERT_EQ(service->coveredUntil(), plugin_->readyUntil());
  }
  EXPECT_TRUE(service->navStateAt(service->coveredUntil(), nav));
  EXPECT_FALSE(service->navStateAt(service->coveredUntil() + 1, nav));
  const Timestamp stamps[] = {service->coveredUntil() - 7'000'000, service->coveredUntil(),
                              service->coveredUntil() + 1};
  NavSample out[3];
  EXPECT_EQ(service->navStatesAt(stamps, 3, out), 2u);
  // A dropped reading (not finite) moves neither.
  ImuSample bad = samples[k];
  bad.accel_b.x() = std::numeric_limits<double>::infinity();
  plugin_->consume(bad);
  EXPECT_EQ(service->coveredUntil(), samples[k - 1].stamp);
  EXPECT_EQ(plugin_->readyUntil(), samples[k - 1].stamp);
}

TEST_F(PluginFixture, CoveredUntilWithAGivenInitialStateStartsAtTheFirstReading) {
  make(initialStateYaml(traj_.nav(1.0)));
  const auto service = services_.get<ImuPropagation>();
  EXPECT_EQ(service->coveredUntil(), kTimestampMin);
  plugin_->consume(traj_.reading(fromSeconds(1.0)));
  EXPECT_EQ(service->coveredUntil(), fromSeconds(1.0));
  plugin_->consume(traj_.reading(fromSeconds(1.005)));
  EXPECT_EQ(service->coveredUntil(), fromSeconds(1.005));
  EXPECT_EQ(service->coveredUntil(), plugin_->readyUntil());
}

TEST(StaticInitializer, AttitudeOfALevelFrontRightDownBody) {
  // Level FRD with yaw 0: R_w_b = diag(1, −1, −1) (DESIGN.md).
  const Eigen::Quaterniond q =
      StaticInitializer::attitudeFromGravity(Eigen::Vector3d(0, 0, -kGravity));
  EXPECT_TRUE(q.toRotationMatrix().isApprox(Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix(), 1e-12));
  // Level front-left-up: identity.
  EXPECT_TRUE(StaticInitializer::attitudeFromGravity(Eigen::Vector3d(0, 0, kGravity))
                  .toRotationMatrix()
                  .isApprox(Eigen::Matrix3d::Identity(), 1e-12));
}

TEST_F(PluginFixture, MotionFromTheStartIsAnInputError) {
  make("{}");
  std::string message;
  Timestamp thrown_at = 0;
  try {
    for (Timestamp t = fromSeconds(1.0); t <= fromSeconds(13.0); t += 5'000'000) {
      thrown_at = t;
      plugin_->consume(traj_.reading(t));
    }
  } catch (const InputError& e) {
    message = e.what();
  }
  ASSERT_FALSE(message.empty()) << "no error for a moving start";
  EXPECT_NE(message.find("no static start"), std::string::npos) << message;
  EXPECT_NE(message.find("sensors.imu0.initial_state"), std::string::npos) << message;
  EXPECT_NE(message.find("1.000000000"), std::string::npos) << message;
  // After max_wait_s (10 s) of data, not before.
  EXPECT_GT(thrown_at, fromSeconds(11.0));
  EXPECT_LT(thrown_at, fromSeconds(11.1));
  EXPECT_FALSE(plugin_->propagator()->initialized());
}

// ---------------------------------------------------------------- propagation service

TEST_F(PluginFixture, PropagatesFromTheInitialStateAndFromKeyframes) {
  make(initialStateYaml(traj_.nav(1.0)));
  auto service = services_.get<ImuPropagation>();
  ASSERT_NE(service, nullptr) << "the service is offered under ImuPropagation::kName";
  feed(testing::readings(traj_, fromSeconds(1.0), fromSeconds(4.0), 5'000'000));
  NavSample nav;
  ASSERT_TRUE(service->navStateAt(fromSeconds(1.7023), nav));
  NavState truth = traj_.nav(1.7023);
  EXPECT_LT((nav.T_w_b.p - truth.p_w_b).norm(), 2e-4);
  EXPECT_LT((nav.v_w - truth.v_w).norm(), 2e-4);
  EXPECT_LT(testing::angleBetween(nav.T_w_b.q, truth.q_w_b), 2e-5);
  const testing::TruthState ts = traj_.at(1.7023);
  EXPECT_LT((nav.omega_b - ts.omega_b).norm(), 1e-3);
  EXPECT_LT((nav.acc_w - ts.a).norm(), 1e-2);
  EXPECT_FALSE(service->navStateAt(fromSeconds(4.001), nav)) << "after the newest reading";
  EXPECT_FALSE(service->navStateAt(fromSeconds(0.9), nav)) << "before the data";

  // A keyframe at 2 s whose CURRENT estimate is 1 m east of the truth, 0.1 m/s faster north,
  // with other biases: propagation after it starts from that estimate.
  NavState kf = traj_.nav(2.0, Eigen::Vector3d(0.01, 0, 0), Eigen::Vector3d(0, 0, 0.001));
  kf.p_w_b.x() += 1.0;
  kf.v_w.y() += 0.1;
  keyframe(0, fromSeconds(2.0), kf);
  ASSERT_TRUE(service->navStateAt(fromSeconds(2.5), nav));
  truth = traj_.nav(2.5);
  EXPECT_EQ(nav.bias_accel, kf.bias_accel);
  EXPECT_EQ(nav.bias_gyro, kf.bias_gyro);
  // Offsets: +1 m east, +0.05 m north from the velocity, plus the (small) bias effect.
  const Eigen::Vector3d offset = nav.T_w_b.p - truth.p_w_b;
  EXPECT_NEAR(offset.x(), 1.0, 0.01);
  EXPECT_NEAR(offset.y(), 0.05, 0.01);
  // Moving the keyframe's estimate moves the propagation.
  registry_.find(state_names::navPose(0))[2] += 2.0;
  NavSample moved;
  ASSERT_TRUE(service->navStateAt(fromSeconds(2.5), moved));
  EXPECT_NEAR(moved.T_w_b.p.z() - nav.T_w_b.p.z(), 2.0, 1e-9);
  // Before the keyframe: still from the initial state.
  ASSERT_TRUE(service->navStateAt(fromSeconds(1.5), nav));
  EXPECT_LT((nav.T_w_b.p - traj_.nav(1.5).p_w_b).norm(), 2e-4);

  // Pre-integrated deltas at the current bias estimate of the keyframe before t0.
  PreintegratedDelta delta;
  ASSERT_TRUE(service->preintegrate(fromSeconds(2.1), fromSeconds(3.0), delta));
  EXPECT_EQ(delta.bias_accel, kf.bias_accel);
  EXPECT_EQ(delta.bias_gyro, kf.bias_gyro);
  EXPECT_EQ(delta.t0, fromSeconds(2.1));
  EXPECT_GT(delta.covariance(0, 0), 0.0);
  EXPECT_GT(delta.dv_dba.norm(), 0.5);
  EXPECT_FALSE(service->preintegrate(fromSeconds(3.0), fromSeconds(4.5), delta));
}

// ---------------------------------------------------------------- factor protocol

TEST_F(PluginFixture, EmitsFactorsBetweenConsecutiveKeyframesAndSplitsThem) {
  make(initialStateYaml(traj_.nav(1.0)) + "");
  feed(testing::readings(traj_, fromSeconds(1.0), fromSeconds(4.0), 5'000'000));
  keyframe(0, fromSeconds(1.0), traj_.nav(1.0));
  keyframe(1, fromSeconds(2.0), traj_.nav(2.0));
  FakeBatch b1;
  plugin_->emit(b1);
  ASSERT_EQ(b1.added.size(), 2u);
  EXPECT_EQ(b1.added[0].second->modality(), 'I');
  EXPECT_EQ(b1.added[0].second->blocks()[0], "nav/0/pose");
  EXPECT_EQ(b1.added[0].second->blocks()[3], "nav/1/speed_bias");
  EXPECT_EQ(b1.added[1].second->modality(), 'P');
  EXPECT_EQ(b1.added[1].second->keyframe(), 0);
  EXPECT_TRUE(b1.retired.empty());
  const FactorId first = b1.added[0].first;

  // Nothing new: nothing emitted (the prior only once).
  FakeBatch b2;
  plugin_->emit(b2);
  EXPECT_TRUE(b2.added.empty());
  EXPECT_TRUE(b2.retired.empty());

  // A keyframe inserted inside the pair (a GNSS fix at 1.4 s) and one after: retire + halves.
  keyframe(2, fromSeconds(1.4), traj_.nav(1.4));
  keyframe(3, fromSeconds(3.0), traj_.nav(3.0));
  FakeBatch b3;
  plugin_->emit(b3);
  EXPECT_EQ(b3.retired, std::vector<FactorId>{first});
  std::set<std::pair<KeyframeId, KeyframeId>> pairs;
  for (const auto& [id, f] : b3.added) {
    const auto* imu = dynamic_cast<const ImuFactor*>(f.get());
    ASSERT_NE(imu, nullptr);
    pairs.insert({imu->from(), imu->to()});
    // Each half is consistent with the (noise-free) truth.
    const auto& names = imu->blocks();
    const double* params[4] = {registry_.find(names[0]), registry_.find(names[1]),
                               registry_.find(names[2]), registry_.find(names[3])};
    Eigen::Matrix<double, 15, 1> e;
    ASSERT_TRUE(imu->evaluate(params, e.data(), nullptr));
    // Only the 200 Hz discretisation remains: a small fraction of one σ (ADIS16465 noise).
    EXPECT_LT(e.cwiseAbs().maxCoeff(), 0.2) << imu->from() << "→" << imu->to();
  }
  const std::set<std::pair<KeyframeId, KeyframeId>> expected{{0, 2}, {2, 1}, {1, 3}};
  EXPECT_EQ(pairs, expected);
  EXPECT_NEAR(dynamic_cast<const ImuFactor&>(*b3.added[0].second).preintegration().deltaTime() +
                  dynamic_cast<const ImuFactor&>(*b3.added[1].second).preintegration().deltaTime(),
              1.0, 1e-12);

  // The bias estimate of keyframe 2 moves beyond the threshold (default 0.005 rad/s):
  // its factor is re-integrated at the new bias.
  EXPECT_EQ(plugin_->reintegrations(), 0);
  registry_.find(state_names::navSpeedBias(2))[6 + 1] = 0.004;  // within: nothing
  FakeBatch b4;
  plugin_->emit(b4);
  EXPECT_TRUE(b4.added.empty());
  registry_.find(state_names::navSpeedBias(2))[6 + 1] = 0.006;
  const FactorId old21 = plugin_->factorIds().at({2, 1});
  FakeBatch b5;
  plugin_->emit(b5);
  EXPECT_EQ(b5.retired, std::vector<FactorId>{old21});
  ASSERT_EQ(b5.added.size(), 1u);
  const auto& again = dynamic_cast<const ImuFactor&>(*b5.added[0].second);
  EXPECT_EQ(again.from(), 2);
  EXPECT_DOUBLE_EQ(again.preintegration().biasGyro().y(), 0.006);
  EXPECT_EQ(plugin_->reintegrations(), 1);

  // Keyframe 0 leaves: nothing to name, its factor is forgotten (the kernel marginalises it).
  FakeMarginalization marg(0);
  plugin_->onMarginalize(marg);
  EXPECT_TRUE(marg.named.empty());
  EXPECT_TRUE(marg.changes_.added.empty() && marg.changes_.retired.empty());
  EXPECT_EQ(plugin_->factorIds().count({0, 2}), 0u);
  EXPECT_EQ(plugin_->factorIds().size(), 2u);
  EXPECT_LE(plugin_->propagator()->buffer().oldest(), fromSeconds(1.4));
  FakeBatch b6;
  plugin_->emit(b6);
  EXPECT_TRUE(b6.added.empty()) << "no prior again, no factor to the marginalised keyframe";

  const auto values = plugin_->report();
  ASSERT_EQ(values.size(), 2u);
  EXPECT_EQ(values[0].key, "imu0.bias_accel");
}

TEST_F(PluginFixture, WaitsForTheDataOfAPair) {
  make(initialStateYaml(traj_.nav(1.0)));
  feed(testing::readings(traj_, fromSeconds(1.0), fromSeconds(1.5), 5'000'000));
  keyframe(0, fromSeconds(1.0), traj_.nav(1.0));
  keyframe(1, fromSeconds(2.0), traj_.nav(2.0));
  FakeBatch batch;
  plugin_->emit(batch);
  ASSERT_EQ(batch.added.size(), 1u);  // the prior only
  EXPECT_EQ(batch.added[0].second->modality(), 'P');
  EXPECT_EQ(plugin_->readyUntil(), fromSeconds(1.5));
  feed(testing::readings(traj_, fromSeconds(1.505), fromSeconds(2.1), 5'000'000));
  FakeBatch later;
  plugin_->emit(later);
  ASSERT_EQ(later.added.size(), 1u);
  EXPECT_EQ(later.added[0].second->modality(), 'I');
}

// ---------------------------------------------------------------- zero-velocity updates

// The keyframes that got a ZeroVelocityFactor in a batch.
std::set<KeyframeId> zeroVelocityKeyframes(const FakeBatch& batch) {
  std::set<KeyframeId> out;
  for (const auto& [id, factor] : batch.added) {
    if (dynamic_cast<const ZeroVelocityFactor*>(factor.get()) != nullptr) out.insert(factor->keyframe());
  }
  return out;
}

// The (i, j) pairs that got a ZeroRotationFactor in a batch.
std::set<std::pair<KeyframeId, KeyframeId>> zeroRotationPairs(const FakeBatch& batch) {
  std::set<std::pair<KeyframeId, KeyframeId>> out;
  for (const auto& [id, factor] : batch.added) {
    if (const auto* f = dynamic_cast<const ZeroRotationFactor*>(factor.get())) out.insert({f->from(), f->to()});
  }
  return out;
}

TEST_F(PluginFixture, HoldsTheVelocityAtZeroUntilMotionBegins) {
  make("{static_init: {min_duration_s: 1.0}}");
  const Eigen::Matrix3d R_rest = Eigen::Vector3d(1, -1, -1).asDiagonal();
  // At rest from 100 s to 105 s, then shaking (staticStart); initialised at 101 s.
  const auto samples = staticStart(5.0, R_rest, Eigen::Vector3d(1e-3, 0, -1e-3), 11);
  auto upTo = [&](double t_s) {
    std::vector<ImuSample> out;
    for (const ImuSample& s : samples) {
      if (s.stamp <= fromSeconds(t_s)) out.push_back(s);
    }
    return out;
  };
  feed(upTo(103.1));
  ASSERT_TRUE(plugin_->propagator()->initialized());
  const NavState rest = plugin_->propagator()->initialState();
  keyframe(0, fromSeconds(101.0), rest);
  keyframe(1, fromSeconds(102.0), rest);
  keyframe(2, fromSeconds(103.0), rest);
  FakeBatch b1;
  plugin_->emit(b1);
  // 103.0 s is not yet covered by a full detector window after it: undecided.
  EXPECT_EQ(zeroVelocityKeyframes(b1), (std::set<KeyframeId>{0, 1}));
  using Pairs = std::set<std::pair<KeyframeId, KeyframeId>>;
  EXPECT_EQ(zeroRotationPairs(b1), (Pairs{{0, 1}}));
  EXPECT_FALSE(plugin_->motionOnset().has_value());

  std::vector<ImuSample> rest_of_data;
  for (const ImuSample& s : samples) {
    if (s.stamp > fromSeconds(103.1)) rest_of_data.push_back(s);
  }
  feed(rest_of_data);
  keyframe(3, fromSeconds(104.9), rest);
  keyframe(4, fromSeconds(105.5), rest);
  FakeBatch b2;
  plugin_->emit(b2);
  // 104.9 s: within one window of the onset, not certain: no update; 105.5 s moves.
  EXPECT_EQ(zeroVelocityKeyframes(b2), (std::set<KeyframeId>{2}));
  EXPECT_EQ(zeroRotationPairs(b2), (Pairs{{1, 2}})) << "none to the moving keyframes";
  ASSERT_TRUE(plugin_->motionOnset().has_value());
  EXPECT_GT(*plugin_->motionOnset(), fromSeconds(104.8));
  EXPECT_LE(*plugin_->motionOnset(), fromSeconds(105.0));
  EXPECT_EQ(plugin_->zeroVelocityFactors(), 3);
  FakeBatch b3;
  plugin_->emit(b3);
  EXPECT_TRUE(zeroVelocityKeyframes(b3).empty()) << "each keyframe decided once";
  EXPECT_TRUE(zeroRotationPairs(b3).empty());
  bool reported = false;
  for (const ReportValue& v : plugin_->report()) {
    if (v.key == "imu0.motion_onset_s") {
      reported = true;
      EXPECT_DOUBLE_EQ(v.values.at(0), toSeconds(*plugin_->motionOnset()));
    }
  }
  EXPECT_TRUE(reported);
}

TEST_F(PluginFixture, NoZeroVelocityUpdatesWhenDisabled) {
  const Eigen::Matrix3d R_rest = Eigen::Vector3d(1, -1, -1).asDiagonal();
  make("{zero_velocity: {enabled: false}}");
  feed(staticStart(5.0, R_rest, Eigen::Vector3d::Zero(), 12));
  keyframe(0, fromSeconds(101.0), plugin_->propagator()->initialState());
  keyframe(1, fromSeconds(102.0), plugin_->propagator()->initialState());
  FakeBatch batch;
  plugin_->emit(batch);
  EXPECT_EQ(batch.added.size(), 2u) << "the IMU factor and the prior";
  EXPECT_TRUE(zeroVelocityKeyframes(batch).empty());
}

TEST_F(PluginFixture, NoZeroVelocityUpdatesWithAGivenInitialState) {
  // A configured initial state says nothing about rest.
  const Eigen::Matrix3d R_rest = Eigen::Vector3d(1, -1, -1).asDiagonal();
  NavState given;
  given.q_w_b = Eigen::Quaterniond(R_rest);
  make(initialStateYaml(given));
  feed(staticStart(5.0, R_rest, Eigen::Vector3d::Zero(), 12));
  keyframe(0, fromSeconds(101.0), given);
  keyframe(1, fromSeconds(102.0), given);
  FakeBatch batch;
  plugin_->emit(batch);
  EXPECT_EQ(batch.added.size(), 2u) << "the IMU factor and the prior";
  EXPECT_TRUE(zeroVelocityKeyframes(batch).empty());
  EXPECT_FALSE(plugin_->motionOnset().has_value());
}

TEST(ImuPluginParameters, ZeroVelocityOptionsAreChecked) {
  RecordingLogger log;
  PluginContext pc{"imu0", "sensors.imu0", "", &log};
  auto configure = [&](const std::string& yaml) {
    auto plugin = std::make_unique<ImuPlugin>();
    plugin->configure(validateParameters(YAML::Load(yaml), plugin->parameters(), "sensors.imu0"), pc);
    return plugin;
  };
  for (const char* bad : {"{zero_velocity: {sigma_mps: -1}}", "{zero_velocity: {sigma_mps: 0}}",
                          "{zero_velocity: {enabled: maybe}}", "{zero_velocity: {window: 1}}"}) {
    try {
      configure(bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("sensors.imu0.zero_velocity."), std::string::npos)
          << e.what();
    }
  }
  const auto plugin = configure("{zero_velocity: {window_s: 0.5, max_accel_change: 0.1}}");
  EXPECT_DOUBLE_EQ(plugin->options().zero_velocity.detector.window_s, 0.5);
  EXPECT_DOUBLE_EQ(plugin->options().zero_velocity.detector.max_accel_change, 0.1);
  EXPECT_DOUBLE_EQ(plugin->options().zero_velocity.sigma_mps, 0.005);
  EXPECT_TRUE(plugin->options().zero_velocity.enabled);
}

}  // namespace
}  // namespace vilog::imu
