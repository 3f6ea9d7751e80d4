// Google Benchmark of one sliding-window solve through the production graph manager: the IG
// estimator of configs/sim/urban_ig.yaml (sim source, imu and gnss sensor plugins, chi2 policy,
// a 20-keyframe window, Algorithm 1 with N1 = 4, N2 = 6), loaded from the build tree's plugin
// folder exactly as `vilog run` loads it.
//
// Each repetition starts a fresh run, feeds measurements until the window is full and the
// GNSS heading alignment is behind it (kWarmupWindows windows, untimed), then each iteration
// solves one more window: GraphManager::solveWindow() (the sensors' emit(), both LM stages,
// the policy, marginalisation of the oldest keyframe, the report), i.e. what timing.csv calls
// backend_ms. Every repetition solves the same kTimedWindows windows of the same seeded
// scenario, so repetitions are comparable and their median is the figure to quote.
//
// BM_WindowAdvance is the baseline measured in the same run: the front end between two windows
// (the source's next(), every sensor's consume(), the keyframe schedule) over the same windows.
// Their ratio tells how much of a whole `vilog run` the backend is.
//
//   graph_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>

#include "graph/graph_manager.h"
#include "graph/graph_options.h"
#include "graph/service_registry.h"
#include "logging/plugin_logger.h"
#include "pipeline/run_assembly.h"
#include "state/state_registry.h"

namespace vilog::kernel {
namespace {

// Windows solved before timing: the 20-keyframe window is full after 20 s of data and the
// GNSS heading alignment (one window of 50 LM iterations) happens near window 48.
constexpr int kWarmupWindows = 130;
// Windows timed per repetition (300 s of data: urban_ig.yaml keeps a keyframe at each 1 Hz
// GNSS fix).
constexpr int kTimedWindows = 300;
// Enough data for the warm-up and the timed windows (with margin).
constexpr const char* kDuration = "source.duration_s=480";

// One in-process estimator run, stepped window by window. It mirrors EstimatorRun::execute()
// (pipeline/estimator_run.cpp) without the outputs: the same initialisation order, the same
// measurement loop, the same keyframe schedule and readiness test.
class WindowStepper {
 public:
  WindowStepper()
      : run_(assembleRun(std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban_ig.yaml",
                         {kDuration}, "", AssemblyScope::kEverything)),
        states_(std::make_unique<StateRegistryImpl>()),
        services_(std::make_unique<ServiceRegistryImpl>()) {
    graph_ = std::make_unique<GraphManager>(*states_, *services_,
                                            graphOptionsFromConfig(run_.effective["estimator"]),
                                            run_.policy);
    for (SensorInstance& sensor : run_.sensors) {
      run_.loggers.push_back(std::make_unique<PluginLogger>(sensor.node.instance));
      const SensorContext context{sensor.node.instance, states_.get(), graph_.get(),
                                  services_.get(), run_.loggers.back().get()};
      sensor.plugin->initialize(context);
    }
    for (SensorInstance& sensor : run_.sensors) {
      graph_->addSensor(sensor.node.instance, sensor.plugin);
    }
    openSource(run_);
  }

  ~WindowStepper() {
    // As EstimatorRun: the graph (whose Problem holds the plugins' factors) before the services.
    graph_.reset();
    services_->clear();
  }

  WindowStepper(const WindowStepper&) = delete;
  WindowStepper& operator=(const WindowStepper&) = delete;

  /// Feeds measurements until a window is ready to solve; false at the end of the data. As the
  /// run loop: the readiness test runs before each measurement is consumed (the one that made
  /// the window ready is kept for the next call).
  bool advance() {
    while (true) {
      if (!has_pending_) {
        if (!run_.source->next(pending_)) return false;
        has_pending_ = true;
      }
      const Timestamp stamp = stampOf(pending_.data);
      if (graph_->readyToSolveBefore(stamp, stream_time_)) return true;
      has_pending_ = false;
      stream_time_ = std::max(stream_time_, stamp);
      for (SensorInstance& sensor : run_.sensors) {
        if (sensor.node.instance != pending_.sensor) continue;
        try {
          sensor.plugin->consume(pending_.data);
        } catch (const std::exception& e) {
          graph_->markFailed(sensor.node.instance, e.what());
        }
      }
      graph_->scheduleKeyframe(stream_time_);
    }
  }

  /// Solves the ready window (the world-frame changes are taken, as the run loop takes them).
  WindowResult solve() {
    WindowResult result = graph_->solveWindow();
    graph_->takeWorldTransforms();
    return result;
  }

  /// advance() then solve(), kWarmupWindows times.
  void warmUp() {
    for (int i = 0; i < kWarmupWindows; ++i) {
      if (!advance()) throw std::runtime_error("graph_benchmark: the data ended in the warm-up");
      solve();
    }
  }

  std::size_t keyframesInWindow() const { return graph_->keyframes().size(); }

 private:
  RunAssembly run_;  // first: destroyed last, after every object its plugins made
  std::unique_ptr<StateRegistryImpl> states_;
  std::unique_ptr<ServiceRegistryImpl> services_;
  std::unique_ptr<GraphManager> graph_;
  Timestamp stream_time_ = 0;
  Measurement pending_;
  bool has_pending_ = false;
};

void BM_WindowSolve(benchmark::State& state) {
  WindowStepper stepper;
  stepper.warmUp();
  for (auto _ : state) {
    state.PauseTiming();
    if (!stepper.advance()) {
      state.SkipWithError("the data ended before the timed windows");
      break;
    }
    state.ResumeTiming();
    const WindowResult result = stepper.solve();
    benchmark::DoNotOptimize(result.record.backend_ms);
  }
  state.counters["keyframes"] = static_cast<double>(stepper.keyframesInWindow());
}

void BM_WindowAdvance(benchmark::State& state) {
  WindowStepper stepper;
  stepper.warmUp();
  for (auto _ : state) {
    if (!stepper.advance()) {
      state.SkipWithError("the data ended before the timed windows");
      break;
    }
    state.PauseTiming();
    stepper.solve();
    state.ResumeTiming();
  }
}

// Fixed iterations: every repetition times the same windows. Wall time (the solver is
// single-threaded, but the machine may be shared: real time is what the realtime factor sees).
BENCHMARK(BM_WindowSolve)
    ->Iterations(kTimedWindows)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK(BM_WindowAdvance)
    ->Iterations(kTimedWindows)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

}  // namespace
}  // namespace vilog::kernel

int main(int argc, char** argv) {
  spdlog::set_level(spdlog::level::err);  // the plugins' info and warnings would swamp the table
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
