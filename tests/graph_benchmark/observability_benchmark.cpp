// Google Benchmark of the calibration observability (eq. 18) of one window, the kernel's
// computeCalibrationObservability: 20 keyframes (pose + speed_bias: 15 tangent dimensions each)
// chained by 15-dimensional IMU-like factors, a camera extrinsic (6) and time offset (1), and
// N inverse-depth features of 2–10 observations each (2-dimensional factors on the anchor pose,
// the observing pose, the extrinsic, the offset and the feature). The factors are linear with
// fixed random Jacobians.
//   BM_CalibrationObservability             the kernel's call: every factor evaluated (through
//                                           evaluateFactor, tangent Jacobians) and the elimination
//   BM_CalibrationObservabilityElimination  the elimination alone: the window linearised once
//                                           outside the timed loop (linearizeObservability)
//   BM_CalibrationObservabilityReference    the square-root implementation before issue 9's
//                                           fast path (tests/graph/calibration_observability_reference.h),
//                                           evaluation included: the baseline, in the same run
// A real reprojection factor costs more to evaluate than these; the elimination is what differs.
//
//   observability_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "../graph/calibration_observability_reference.h"
#include "graph/calibration_observability.h"
#include "state/state_registry.h"
#include "vilog/state_names.h"

namespace vilog::kernel {
namespace {

// e = Σ_i A_i x_i − b with fixed random A_i (ambient Jacobians).
class LinearFactor final : public Factor {
 public:
  LinearFactor(Modality m, KeyframeId kf, int dim, std::vector<std::string> blocks,
               std::vector<int> sizes, std::mt19937& rng)
      : Factor(m, kf, dim, std::move(blocks)), sizes_(std::move(sizes)) {
    std::normal_distribution<double> n(0.0, 1.0);
    for (int s : sizes_) {
      std::vector<double> a(static_cast<std::size_t>(dim * s));
      for (double& v : a) v = n(rng);
      A_.push_back(std::move(a));
    }
  }
  bool evaluate(const double* const* p, double* r, double** J) const override {
    const int dim = residualDim();
    for (int k = 0; k < dim; ++k) r[k] = 0.0;
    for (std::size_t i = 0; i < sizes_.size(); ++i) {
      for (int k = 0; k < dim; ++k) {
        for (int c = 0; c < sizes_[i]; ++c) r[k] += A_[i][k * sizes_[i] + c] * p[i][c];
      }
      if (J != nullptr && J[i] != nullptr) {
        std::copy(A_[i].begin(), A_[i].end(), J[i]);
      }
    }
    return true;
  }

 private:
  std::vector<int> sizes_;
  std::vector<std::vector<double>> A_;
};

struct SyntheticWindow {
  explicit SyntheticWindow(int features) {
    std::mt19937 rng(7);
    const double pose[7] = {0, 0, 0, 0, 0, 0, 1};
    const double zeros[9] = {};
    constexpr int kKeyframes = 20;
    for (int k = 0; k < kKeyframes; ++k) {
      states.create(state_names::navPose(k), ManifoldKind::kPose, 0, pose, "kernel", k);
      states.create(state_names::navSpeedBias(k), ManifoldKind::kEuclidean, 9, zeros, "kernel", k);
      problem.variables.push_back(state_names::navPose(k));
      problem.variables.push_back(state_names::navSpeedBias(k));
      if (k > 0) {
        factors.push_back(std::make_unique<LinearFactor>(
            'I', k, 15,
            std::vector<std::string>{state_names::navPose(k - 1), state_names::navSpeedBias(k - 1),
                                     state_names::navPose(k), state_names::navSpeedBias(k)},
            std::vector<int>{7, 9, 7, 9}, rng));
      }
    }
    states.create("calib/cam0/extrinsic", ManifoldKind::kPose, 0, pose, "cam0");
    states.create("calib/cam0/dt", ManifoldKind::kEuclidean, 1, zeros, "cam0");
    problem.calibration["cam0"] = {"calib/cam0/extrinsic", "calib/cam0/dt"};
    std::uniform_int_distribution<int> anchor(0, kKeyframes - 3);
    std::uniform_int_distribution<int> count(2, 10);
    for (int f = 0; f < features; ++f) {
      const std::string name = "feat/cam0/" + std::to_string(f);
      const double depth = 0.2;
      const int a = anchor(rng);
      states.create(name, ManifoldKind::kEuclidean, 1, &depth, "cam0", a);
      problem.variables.push_back(name);
      const int n = std::min(count(rng), kKeyframes - a);
      for (int j = a + 1; j < a + n; ++j) {
        factors.push_back(std::make_unique<LinearFactor>(
            'V', j, 2,
            std::vector<std::string>{state_names::navPose(a), state_names::navPose(j),
                                     "calib/cam0/extrinsic", "calib/cam0/dt", name},
            std::vector<int>{7, 7, 7, 1, 1}, rng));
      }
    }
    for (const auto& f : factors) problem.measurement_factors.push_back(f.get());
    problem.hold_below = 1.0;
  }
  StateRegistryImpl states;
  ObservabilityProblem problem;
  std::vector<std::unique_ptr<Factor>> factors;
};

void BM_CalibrationObservability(benchmark::State& state) {
  const SyntheticWindow window(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto result = computeCalibrationObservability(window.problem, window.states);
    benchmark::DoNotOptimize(result);
  }
  state.counters["factors"] = static_cast<double>(window.factors.size());
}
BENCHMARK(BM_CalibrationObservability)->Arg(0)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_CalibrationObservabilityElimination(benchmark::State& state) {
  const SyntheticWindow window(static_cast<int>(state.range(0)));
  const ObservabilityJacobians jacobians = linearizeObservability(window.problem, window.states);
  for (auto _ : state) {
    auto result = computeCalibrationObservability(jacobians);
    benchmark::DoNotOptimize(result);
  }
  state.counters["factors"] = static_cast<double>(window.factors.size());
}
BENCHMARK(BM_CalibrationObservabilityElimination)->Arg(0)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_CalibrationObservabilityReference(benchmark::State& state) {
  const SyntheticWindow window(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto result = reference::computeCalibrationObservability(window.problem, window.states);
    benchmark::DoNotOptimize(result);
  }
  state.counters["factors"] = static_cast<double>(window.factors.size());
}
BENCHMARK(BM_CalibrationObservabilityReference)->Arg(0)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vilog::kernel

BENCHMARK_MAIN();
