// Google Benchmark: pre-integration of 1 s of 200 Hz IMU (200 mid-point intervals with the
// 15×15 covariance and bias Jacobian), the same from the buffer (interpolated ends), a
// re-integration at new biases, one ImuFactor evaluation with Jacobians, and the propagation
// service at the 1024 column times of a 0.1 s LiDAR sweep: navStatesAt() (one pass) against
// navStateAt() stamp by stamp (the baseline, same run).
//   cmake --build <build> --target imu_benchmark
//   <build>/bin/imu_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//   <build>/bin/imu_benchmark --benchmark_filter=BM_SweepColumns --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true      (the sweep alone, one command line)
#include <memory>
#include <unordered_map>

#include <benchmark/benchmark.h>

#include "imu_buffer.h"
#include "imu_factor.h"
#include "imu_propagator.h"
#include "imu_test_util.h"
#include "vilog/state_names.h"

namespace {

using vilog::imu::testing::AnalyticTrajectory;

std::vector<vilog::ImuSample> oneSecond() {
  return vilog::imu::testing::readings(AnalyticTrajectory(), vilog::fromSeconds(1.0),
                                       vilog::fromSeconds(2.0), 5'000'000);
}

void BM_Preintegrate1s200Hz(benchmark::State& state) {
  const auto samples = oneSecond();
  const vilog::imu::ImuNoise noise;
  for (auto _ : state) {
    auto pre = vilog::imu::testing::integrateAll(samples, noise, Eigen::Vector3d::Zero(),
                                                 Eigen::Vector3d::Zero());
    benchmark::DoNotOptimize(pre.covariance());
  }
}
BENCHMARK(BM_Preintegrate1s200Hz)->Unit(benchmark::kMicrosecond);

void BM_PreintegrateFromBuffer1s200Hz(benchmark::State& state) {
  vilog::imu::ImuBuffer buffer;
  for (const auto& s : vilog::imu::testing::readings(AnalyticTrajectory(), vilog::fromSeconds(0.0),
                                                     vilog::fromSeconds(3.0), 5'000'000)) {
    buffer.push(s);
  }
  const vilog::imu::ImuNoise noise;
  for (auto _ : state) {
    auto pre = buffer.preintegrate(vilog::fromSeconds(1.0013), vilog::fromSeconds(2.0013), noise,
                                   Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    benchmark::DoNotOptimize(pre->covariance());
  }
}
BENCHMARK(BM_PreintegrateFromBuffer1s200Hz)->Unit(benchmark::kMicrosecond);

void BM_PropagateDeltasOnly1s200Hz(benchmark::State& state) {
  vilog::imu::ImuBuffer buffer;
  for (const auto& s : oneSecond()) buffer.push(s);
  const vilog::imu::ImuNoise noise;
  for (auto _ : state) {
    auto pre = buffer.preintegrate(vilog::fromSeconds(1.0), vilog::fromSeconds(2.0), noise,
                                   Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), false);
    benchmark::DoNotOptimize(pre->deltaP());
  }
}
BENCHMARK(BM_PropagateDeltasOnly1s200Hz)->Unit(benchmark::kMicrosecond);

void BM_ImuFactorEvaluateWithJacobians(benchmark::State& state) {
  const AnalyticTrajectory traj;
  const auto pre = vilog::imu::testing::integrateAll(oneSecond(), vilog::imu::ImuNoise{},
                                                     Eigen::Vector3d::Zero(),
                                                     Eigen::Vector3d::Zero());
  const vilog::imu::ImuFactor factor(0, 1, pre);
  const auto a = traj.nav(1.0), b = traj.nav(2.0);
  double pi[7] = {a.p_w_b.x(), a.p_w_b.y(), a.p_w_b.z(), a.q_w_b.x(), a.q_w_b.y(), a.q_w_b.z(), a.q_w_b.w()};
  double pj[7] = {b.p_w_b.x(), b.p_w_b.y(), b.p_w_b.z(), b.q_w_b.x(), b.q_w_b.y(), b.q_w_b.z(), b.q_w_b.w()};
  double si[9] = {a.v_w.x(), a.v_w.y(), a.v_w.z(), 0, 0, 0, 0, 0, 0};
  double sj[9] = {b.v_w.x(), b.v_w.y(), b.v_w.z(), 0, 0, 0, 0, 0, 0};
  const double* params[4] = {pi, si, pj, sj};
  double e[15], j0[105], j1[135], j2[105], j3[135];
  double* jac[4] = {j0, j1, j2, j3};
  for (auto _ : state) {
    factor.evaluate(params, e, jac);
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(j3);
  }
}
BENCHMARK(BM_ImuFactorEvaluateWithJacobians)->Unit(benchmark::kMicrosecond);

// The state registry as the kernel keeps it (blocks by name in a hash map), reduced to what the
// propagator reads: this benchmark links no kernel.
class MapRegistry final : public vilog::StateRegistry {
 public:
  double* create(const std::string& name, vilog::ManifoldKind kind, int euclidean_size,
                 const double* initial, const std::string& owner,
                 vilog::KeyframeId anchor) override {
    Block& b = blocks_[name];
    const int n = kind == vilog::ManifoldKind::kPose ? 7 : euclidean_size;
    b.values.assign(initial, initial + n);
    b.info.name = name;
    b.info.kind = kind;
    b.info.ambient_size = n;
    b.info.owner = owner;
    b.info.anchor = anchor;
    return b.values.data();
  }
  double* find(const std::string& name) override {
    const auto it = blocks_.find(name);
    return it == blocks_.end() ? nullptr : it->second.values.data();
  }
  const double* find(const std::string& name) const override {
    const auto it = blocks_.find(name);
    return it == blocks_.end() ? nullptr : it->second.values.data();
  }
  const vilog::BlockInfo* info(const std::string& name) const override {
    const auto it = blocks_.find(name);
    return it == blocks_.end() ? nullptr : &it->second.info;
  }
  void setConstant(const std::string&, bool) override {}
  std::vector<std::string> ownedBy(const std::string&) const override { return {}; }

 private:
  struct Block {
    std::vector<double> values;
    vilog::BlockInfo info;
  };
  std::unordered_map<std::string, Block> blocks_;
};

// A window as the propagator sees it during a run: 200 Hz readings of a moving trajectory, 20
// keyframes 0.3 s apart (at 0.3 s ... 6.0 s, between readings) whose estimates are off the truth
// and carry biases, readings up to 6.25 s; and the 1024 column times of the newest 0.1 s sweep,
// uniformly spread over [5.95 s, 6.05 s]: the sweep straddles the newest keyframe (two anchors).
struct SweepWindow {
  static constexpr int kColumns = 1024;
  MapRegistry registry;
  vilog::imu::ImuPropagator propagator;
  std::vector<vilog::Timestamp> columns;

  SweepWindow() {
    const AnalyticTrajectory traj;
    propagator.setStates(&registry);
    propagator.setInitialState(vilog::fromSeconds(0.1), traj.nav(0.1));
    for (vilog::Timestamp t = vilog::fromSeconds(0.1); t <= vilog::fromSeconds(6.25);
         t += 5'000'000) {
      propagator.buffer().push(traj.reading(t));
    }
    for (vilog::KeyframeId k = 1; k <= 20; ++k) {
      const vilog::Timestamp stamp = vilog::fromSeconds(0.3 * static_cast<double>(k)) + 1'234;
      const vilog::imu::NavState s = traj.nav(vilog::toSeconds(stamp),
                                              Eigen::Vector3d(0.02, -0.01, 0.03),
                                              Eigen::Vector3d(0.001, 0.002, -0.003));
      const double pose[7] = {s.p_w_b.x() + 0.01, s.p_w_b.y(), s.p_w_b.z(), s.q_w_b.x(),
                              s.q_w_b.y(),        s.q_w_b.z(), s.q_w_b.w()};
      double sb[9];
      for (int i = 0; i < 3; ++i) {
        sb[i] = s.v_w[i];
        sb[3 + i] = s.bias_accel[i];
        sb[6 + i] = s.bias_gyro[i];
      }
      registry.create(vilog::state_names::navPose(k), vilog::ManifoldKind::kPose, 0, pose,
                      "kernel", k);
      registry.create(vilog::state_names::navSpeedBias(k), vilog::ManifoldKind::kEuclidean, 9, sb,
                      "kernel", k);
      propagator.addKeyframe(vilog::KeyframeInfo{k, stamp});
    }
    const vilog::Timestamp t_begin = vilog::fromSeconds(5.95);
    for (int i = 0; i < kColumns; ++i) {
      columns.push_back(t_begin + (static_cast<vilog::Timestamp>(i) * 100'000'000) /
                                      (kColumns - 1));
    }
  }
};

void BM_SweepColumns_NavStatesAt(benchmark::State& state) {
  SweepWindow w;
  std::vector<vilog::NavSample> out(w.columns.size());
  const vilog::ImuPropagation& service = w.propagator;
  for (auto _ : state) {
    const std::size_t n = service.navStatesAt(w.columns.data(), w.columns.size(), out.data());
    if (n != w.columns.size()) state.SkipWithError("a column time was refused");
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(w.columns.size()));
}
BENCHMARK(BM_SweepColumns_NavStatesAt)->Unit(benchmark::kMicrosecond);

void BM_SweepColumns_NavStateAtEach(benchmark::State& state) {
  SweepWindow w;
  std::vector<vilog::NavSample> out(w.columns.size());
  const vilog::ImuPropagation& service = w.propagator;
  for (auto _ : state) {
    for (std::size_t i = 0; i < w.columns.size(); ++i) {
      if (!service.navStateAt(w.columns[i], out[i])) state.SkipWithError("a column time was refused");
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(w.columns.size()));
}
BENCHMARK(BM_SweepColumns_NavStateAtEach)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
