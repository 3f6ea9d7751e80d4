// Marginalisation through the production GraphManager on a nonlinear problem: 60 keyframes
// (0.5 s apart) of simulated IMU motion with seeded noise, the imu plugin's ImuFactor between
// consecutive keyframes, the gnss plugin's lever-arm GnssFactor on every second keyframe (seeded
// noise) and the ImuPriorFactor on the first. The sliding window of 20 with Schur
// marginalisation must end close to the full-batch estimate of the same factors; dropping the
// leaving keyframes instead (marginalize: false) must end clearly farther from it.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "gnss_factor.h"
#include "graph_test_util.h"
#include "imu_factor.h"
#include "imu_noise.h"
#include "imu_test_util.h"
#include "preintegration.h"
#include "vilog/pose.h"
#include "vilog/so3.h"
#include "vilog/state_names.h"

namespace vilog::kernel::test {
namespace {

using imu::ImuNoise;
using imu::NavState;
using imu::Preintegration;

constexpr int kKeyframes = 60;
constexpr Timestamp kKeyframeSpacing = 500'000'000;  // 0.5 s
constexpr Timestamp kImuPeriod = 5'000'000;          // 200 Hz
constexpr int kWindow = 20;
const Eigen::Vector3d kBiasAccel(0.04, -0.03, 0.02);     // truth, m/s²
const Eigen::Vector3d kBiasGyro(0.002, -0.0015, 0.001);  // truth, rad/s
const Eigen::Vector3d kLeverArm(0.0, -0.07, -0.365);     // p_b_antenna (DESIGN.md)
const Eigen::Vector3d kGnssSigma(0.05, 0.05, 0.10);      // m (E, N, U)

/// The simulated data, the same for every run: the analytic trajectory of tests/imu, its IMU
/// readings with white noise (ADIS16465 densities) and constant biases, the pre-integration of
/// each keyframe interval (at zero bias, the estimator's initial guess), and the GNSS fixes of
/// the even keyframes (antenna position + Gaussian noise).
struct SimulatedData {
  SimulatedData() {
    std::mt19937 rng(20261212);
    std::normal_distribution<double> unit(0.0, 1.0);
    const double dt = toSeconds(kImuPeriod);
    const double gyro_sigma = noise.gyroscope_noise_density / std::sqrt(dt);
    const double accel_sigma = noise.accelerometer_noise_density / std::sqrt(dt);
    std::vector<ImuSample> samples;
    const Timestamp end = (kKeyframes - 1) * kKeyframeSpacing;
    for (Timestamp t = 0; t <= end; t += kImuPeriod) {
      ImuSample m = trajectory.reading(t);
      for (int i = 0; i < 3; ++i) {
        m.gyro_b[i] += kBiasGyro[i] + gyro_sigma * unit(rng);
        m.accel_b[i] += kBiasAccel[i] + accel_sigma * unit(rng);
      }
      samples.push_back(m);
    }
    const std::size_t per_interval = static_cast<std::size_t>(kKeyframeSpacing / kImuPeriod);
    for (int k = 0; k + 1 < kKeyframes; ++k) {
      Preintegration pre(noise, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
      for (std::size_t s = k * per_interval; s < (k + 1) * per_interval; ++s) {
        pre.integrate(toSeconds(samples[s + 1].stamp - samples[s].stamp), samples[s].gyro_b,
                      samples[s].accel_b, samples[s + 1].gyro_b, samples[s + 1].accel_b);
      }
      intervals.push_back(pre);
    }
    for (int k = 0; k < kKeyframes; ++k) {
      const NavState x = truth(k);
      Eigen::Vector3d fix = x.p_w_b + x.q_w_b * kLeverArm;
      for (int i = 0; i < 3; ++i) fix[i] += kGnssSigma[i] * unit(rng);
      fixes.push_back(fix);
    }
    // The IMU's initial state (what the imu plugin's initialisation would give): off the truth.
    initial = truth(0);
    initial.p_w_b += Eigen::Vector3d(0.8, -0.5, 0.3);
    initial.q_w_b = (so3::exp(Eigen::Vector3d(0.01, -0.01, 0.08)) * initial.q_w_b).normalized();
    initial.v_w += Eigen::Vector3d(0.05, -0.05, 0.02);
    initial.bias_accel.setZero();
    initial.bias_gyro.setZero();
  }
  NavState truth(int k) const {
    return trajectory.nav(toSeconds(k * kKeyframeSpacing), kBiasAccel, kBiasGyro);
  }
  imu::testing::AnalyticTrajectory trajectory;
  ImuNoise noise;
  std::vector<Preintegration> intervals;  // [k] spans keyframes k → k + 1
  std::vector<Eigen::Vector3d> fixes;     // [k] the fix at keyframe k (used on even k)
  NavState initial;
};

const SimulatedData& data() {
  static const SimulatedData d;
  return d;
}

NavState readState(const StateRegistryImpl& states, KeyframeId kf) {
  const double* pose = states.find(state_names::navPose(kf));
  const double* sb = states.find(state_names::navSpeedBias(kf));
  NavState x;
  const Pose T = Pose::fromArray(pose);
  x.p_w_b = T.p;
  x.q_w_b = T.q.normalized();
  x.v_w = Eigen::Vector3d(sb);
  x.bias_accel = Eigen::Vector3d(sb + 3);
  x.bias_gyro = Eigen::Vector3d(sb + 6);
  return x;
}

/// ImuPropagation as the imu plugin offers it: from the newest keyframe at or before t at its
/// current estimate, through the pre-integrated intervals (first-order corrected for that
/// keyframe's biases); before the first keyframe, from the initial state. Keyframe times only.
class SimPropagation final : public ImuPropagation {
 public:
  explicit SimPropagation(const StateRegistryImpl& states) : states_(states) {}
  void attach(const GraphManager* graph) { graph_ = graph; }
  bool navStateAt(Timestamp t, NavSample& out) const override {
    if (t < 0 || t % kKeyframeSpacing != 0 || t / kKeyframeSpacing >= kKeyframes) return false;
    NavState x = data().initial;
    std::int64_t from = 0;
    for (const KeyframeInfo& k : graph_->keyframes()) {
      if (k.stamp <= t) {
        x = readState(states_, k.id);
        from = k.stamp / kKeyframeSpacing;
      }
    }
    for (std::int64_t i = from; i < t / kKeyframeSpacing; ++i) x = data().intervals[i].predict(x);
    out.stamp = t;
    out.T_w_b = Pose(x.p_w_b, x.q_w_b);
    out.v_w = x.v_w;
    out.bias_accel = x.bias_accel;
    out.bias_gyro = x.bias_gyro;
    return true;
  }
  bool preintegrate(Timestamp, Timestamp, PreintegratedDelta&) const override { return false; }
  Timestamp coveredUntil() const override { return (kKeyframes - 1) * kKeyframeSpacing; }

 private:
  const StateRegistryImpl& states_;
  const GraphManager* graph_ = nullptr;
};

/// Algorithm 1 with many LM iterations and tight tolerances; a keyframe every 0.5 s exactly.
GraphOptions tightOptions(int window, bool marginalize) {
  GraphOptions options;
  options.window = window;
  options.marginalize = marginalize;
  options.lm_iterations_first = 20;
  options.lm_iterations_second = 30;
  options.function_tolerance = 1e-12;
  options.gradient_tolerance = 1e-12;
  options.parameter_tolerance = 1e-12;
  options.keyframe.min_interval = 0;
  options.keyframe.max_interval = kKeyframeSpacing;
  options.keyframe.min_translation_m = 1e9;
  options.keyframe.min_rotation_rad = 1e9;
  return options;
}

/// One run of the estimator: the kernel's graph manager with an `imu0` sensor (ImuFactor per new
/// keyframe pair, ImuPriorFactor on the first keyframe) and a `gnss0` sensor (GnssFactor on the
/// even keyframes); no policy (nothing culled, so every run holds the same factors). Each
/// keyframe is made by scheduleKeyframe() and solved as the run loop does.
struct EstimatorRun {
  explicit EstimatorRun(GraphOptions options)
      : propagation(std::make_shared<SimPropagation>(states)) {
    services.offer(ImuPropagation::kName, propagation);
    graph = std::make_unique<GraphManager>(states, services, std::move(options), nullptr);
    propagation->attach(graph.get());
    imu = addSensor("imu0", modality::kImu);
    gnss = addSensor("gnss0", modality::kGnss);
    imu->on_emit = [this](WindowBatch& batch) {
      for (const KeyframeInfo& k : graph->keyframes()) {
        if (imu_emitted != kNoKeyframe && k.id <= imu_emitted) continue;
        if (k.id == 0) {
          batch.add(std::make_shared<imu::ImuPriorFactor>(0, data().initial,
                                                          imu::ImuPriorFactor::Sigmas{}));
        } else {
          batch.add(std::make_shared<imu::ImuFactor>(k.id - 1, k.id, data().intervals[k.id - 1]));
        }
        imu_emitted = k.id;
      }
    };
    gnss->on_emit = [this](WindowBatch& batch) {
      const Eigen::Matrix3d S = kGnssSigma.cwiseInverse().asDiagonal();
      for (const KeyframeInfo& k : graph->keyframes()) {
        if (gnss_emitted != kNoKeyframe && k.id <= gnss_emitted) continue;
        if (k.id % 2 == 0) {
          batch.add(std::make_shared<gnss::GnssFactor>(k.id, state_names::navPose(k.id),
                                                       data().fixes[k.id], S, kLeverArm));
        }
        gnss_emitted = k.id;
      }
    };
    for (int k = 0; k < kKeyframes; ++k) {
      const Timestamp t = k * kKeyframeSpacing;
      if (graph->scheduleKeyframe(t) != k || !graph->readyToSolve(t)) {
        ADD_FAILURE() << "no keyframe or no solve at t = " << toSeconds(t);
        return;
      }
      marginalized += static_cast<int>(graph->solveWindow().marginalized.size());
    }
  }
  std::shared_ptr<HookSensor> addSensor(const std::string& name, Modality m) {
    auto sensor = std::make_shared<HookSensor>(m);
    sensor->initialize(SensorContext{name, &states, graph.get(), &services, nullptr});
    graph->addSensor(name, sensor);
    return sensor;
  }
  StateRegistryImpl states;
  ServiceRegistryImpl services;
  std::shared_ptr<SimPropagation> propagation;
  std::unique_ptr<GraphManager> graph;
  std::shared_ptr<HookSensor> imu;
  std::shared_ptr<HookSensor> gnss;
  KeyframeId imu_emitted = kNoKeyframe;
  KeyframeId gnss_emitted = kNoKeyframe;
  int marginalized = 0;
};

/// The largest difference over the keyframes of `window`'s final window between its states and
/// those of `reference` (position m, rotation angle rad, velocity m/s, biases).
struct StateDifference {
  double position = 0.0, rotation = 0.0, velocity = 0.0, bias_accel = 0.0, bias_gyro = 0.0;
};

StateDifference difference(const EstimatorRun& window, const EstimatorRun& reference) {
  StateDifference d;
  for (const KeyframeInfo& k : window.graph->keyframes()) {
    const NavState a = readState(window.states, k.id);
    const NavState b = readState(reference.states, k.id);
    d.position = std::max(d.position, (a.p_w_b - b.p_w_b).norm());
    d.rotation = std::max(d.rotation, imu::testing::angleBetween(a.q_w_b, b.q_w_b));
    d.velocity = std::max(d.velocity, (a.v_w - b.v_w).norm());
    d.bias_accel = std::max(d.bias_accel, (a.bias_accel - b.bias_accel).norm());
    d.bias_gyro = std::max(d.bias_gyro, (a.bias_gyro - b.bias_gyro).norm());
  }
  return d;
}

std::ostream& operator<<(std::ostream& os, const StateDifference& d) {
  return os << "position " << d.position << " m, rotation " << d.rotation << " rad, velocity "
            << d.velocity << " m/s, bias_accel " << d.bias_accel << " m/s², bias_gyro "
            << d.bias_gyro << " rad/s";
}

// The batch: a window larger than all keyframes (nothing leaves), solved as the run loop does.
const EstimatorRun& batchRun() {
  static const EstimatorRun run(tightOptions(kKeyframes + 10, true));
  return run;
}

TEST(NonlinearMarginalization, BatchIsNearTheTruth) {
  const EstimatorRun& batch = batchRun();
  ASSERT_EQ(static_cast<int>(batch.graph->keyframes().size()), kKeyframes);
  EXPECT_EQ(batch.marginalized, 0);
  EXPECT_TRUE(batch.graph->priorIds().empty());
  // Sanity of the problem itself (an estimate, not the truth: GNSS noise 5 cm / 10 cm).
  double worst_position = 0.0, worst_rotation = 0.0;
  for (int k = 0; k < kKeyframes; ++k) {
    const NavState x = readState(batch.states, k);
    const NavState t = data().truth(k);
    worst_position = std::max(worst_position, (x.p_w_b - t.p_w_b).norm());
    worst_rotation = std::max(worst_rotation, imu::testing::angleBetween(x.q_w_b, t.q_w_b));
  }
  EXPECT_LT(worst_position, 0.2);
  EXPECT_LT(worst_rotation, 0.02);
  // The initial state was 1 m and 0.08 rad off: the solve moved it.
  const NavState first = readState(batch.states, 0);
  EXPECT_LT((first.p_w_b - data().truth(0).p_w_b).norm(), 0.2);
  std::cout << "batch vs truth: position " << worst_position << " m, rotation " << worst_rotation
            << " rad\n";
}

// Bounds: 3-7x what was measured (GCC 12 / Ceres 2.1, this seed); the marginalisation's only
// approximation here is the prior's fixed linearisation point, and the estimate has converged
// (10 + 20 and 30 + 50 iterations give the same differences to 0.1 %).
constexpr double kPositionBound = 1e-3;   // measured 0.30 mm
constexpr double kRotationBound = 1e-4;   // measured 2.4e-5 rad
constexpr double kVelocityBound = 1e-3;   // measured 0.17 mm/s
constexpr double kBiasAccelBound = 3e-4;  // measured 8.3e-5 m/s²
constexpr double kBiasGyroBound = 1e-5;   // measured 1.5e-6 rad/s

TEST(NonlinearMarginalization, SlidingWindowStaysCloseToBatch) {
  const EstimatorRun window(tightOptions(kWindow, true));
  ASSERT_EQ(static_cast<int>(window.graph->keyframes().size()), kWindow);
  ASSERT_EQ(window.marginalized, kKeyframes - kWindow);
  EXPECT_EQ(window.graph->keyframes().front().id, kKeyframes - kWindow);
  // One prior, on the oldest staying keyframe's nav blocks (the IMU chain's only link back).
  ASSERT_EQ(window.graph->priorIds().size(), 1u);
  std::vector<std::string> prior_blocks;
  for (const auto& block : window.graph->prior()->priorBlocks()) prior_blocks.push_back(block.name);
  EXPECT_EQ(prior_blocks,
            (std::vector<std::string>{state_names::navPose(kKeyframes - kWindow),
                                      state_names::navSpeedBias(kKeyframes - kWindow)}));
  const StateDifference d = difference(window, batchRun());
  std::cout << "marginalised window vs batch: " << d << "\n";
  EXPECT_LT(d.position, kPositionBound);
  EXPECT_LT(d.rotation, kRotationBound);
  EXPECT_LT(d.velocity, kVelocityBound);
  EXPECT_LT(d.bias_accel, kBiasAccelBound);
  EXPECT_LT(d.bias_gyro, kBiasGyroBound);
}

TEST(NonlinearMarginalization, DroppingInsteadOfMarginalizingIsFartherFromBatch) {
  // marginalize: false drops the leaving keyframe and its factors (no prior): the window loses
  // the information of the first 40 keyframes, and its estimate must break every bound above
  // by a wide margin (measured: 0.26 m, 0.072 rad, 0.37 m/s, 0.063 m/s², 0.012 rad/s, i.e.
  // 850x, 2900x, 2200x, 770x and 8500x the marginalised differences).
  const EstimatorRun dropped(tightOptions(kWindow, false));
  ASSERT_EQ(static_cast<int>(dropped.graph->keyframes().size()), kWindow);
  EXPECT_TRUE(dropped.graph->priorIds().empty());
  const StateDifference d = difference(dropped, batchRun());
  std::cout << "dropped window vs batch: " << d << "\n";
  EXPECT_GT(d.position, 10.0 * kPositionBound);
  EXPECT_GT(d.rotation, 10.0 * kRotationBound);
  EXPECT_GT(d.velocity, 10.0 * kVelocityBound);
  EXPECT_GT(d.bias_accel, 10.0 * kBiasAccelBound);
  EXPECT_GT(d.bias_gyro, 10.0 * kBiasGyroBound);
}

}  // namespace
}  // namespace vilog::kernel::test
