// Google Benchmark: pre-integration of 1 s of 200 Hz IMU (200 mid-point intervals with the
// 15×15 covariance and bias Jacobian), the same from the buffer (interpolated ends), a
// re-integration at new biases, and one ImuFactor evaluation with Jacobians.
//   cmake --build <build> --target imu_benchmark
//   <build>/bin/imu_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "imu_buffer.h"
#include "imu_factor.h"
#include "imu_test_util.h"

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

}  // namespace

BENCHMARK_MAIN();
