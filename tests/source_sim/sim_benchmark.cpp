// Generation speed of the `sim` source: the 1200 s urban scenario with all four sensors streamed
// (as a run consumes it), rays per second of the indexed caster against brute force, and the
// cost of one rendered frame (source.camera.output: images) at the i2Nav camera's 1600 × 1200
// and EuRoC cam0's 752 × 480, against a feature-mode frame of the same camera.
//   sim_benchmark --benchmark_repetitions=3
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include "random_stream.h"
#include "sim_source.h"

namespace {

// The urban scenario at its default start heading (37 deg: turned boxes), or at `heading`.
std::unique_ptr<vilog::sim::SimSource> makeUrban(double duration, const std::string& heading = "") {
  auto source = std::make_unique<vilog::sim::SimSource>();
  source->configure(YAML::Load("{scenario: urban, duration_s: " + std::to_string(duration) +
                               (heading.empty() ? "" : ", start_heading_deg: " + heading) + "}"),
                    vilog::PluginContext{"source", "source", "", nullptr});
  vilog::SourceContext context;
  for (const auto& [name, plugin] : {std::pair{"imu0", "imu"}, {"cam0", "camera"}, {"lidar0", "lidar"}, {"gnss0", "gnss"}}) {
    context.sensors.push_back(vilog::SensorRequest{name, plugin, "", YAML::Node()});
  }
  source->open(context);
  return source;
}

void BM_UrbanAllSensorsStreamed(benchmark::State& state) {
  const double duration = static_cast<double>(state.range(0));
  for (auto _ : state) {
    auto source = makeUrban(duration);
    vilog::Measurement m;
    size_t n = 0;
    while (source->next(m)) ++n;
    benchmark::DoNotOptimize(n);
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(duration * state.iterations(), benchmark::Counter::kIsRate);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["peak_rss_mb"] = usage.ru_maxrss / 1024.0;
}
BENCHMARK(BM_UrbanAllSensorsStreamed)->Arg(1200)->Arg(60)->Unit(benchmark::kSecond)->Iterations(1);

template <bool kIndexed, bool kAxisAligned = false>
void BM_Rays(benchmark::State& state) {
  auto source = makeUrban(1200, kAxisAligned ? "0" : "");
  const auto& caster = source->caster();
  const auto& traj = source->scenario().trajectory;
  vilog::sim::RandomStream rng(1, "bench");
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> rays;
  for (int i = 0; i < 4096; ++i) {
    const Eigen::Vector3d o = traj.poseAt(rng.uniform(0, 1200)).p;
    Eigen::Vector3d d = rng.normal3();
    d.z() *= 0.3;
    rays.emplace_back(o, d.normalized());
  }
  size_t i = 0;
  for (auto _ : state) {
    vilog::sim::RayHit hit;
    const auto& r = rays[i++ & 4095];
    benchmark::DoNotOptimize(kIndexed ? caster.cast(r.first, r.second, 100.0, hit)
                                      : caster.castBruteForce(r.first, r.second, 100.0, hit));
  }
  state.counters["rays_per_s"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Rays<true>)->Name("BM_RaysIndexed");
BENCHMARK(BM_Rays<false>)->Name("BM_RaysBruteForce");
// Heading 0: every box axis-aligned (the slab test without the turn), the baseline of the above.
BENCHMARK(BM_Rays<true, true>)->Name("BM_RaysIndexedHeading0");

// One camera frame after another, urban from 40 s on (driving). state.range(0): 0 = the i2Nav
// camera (1600 × 1200, the default), 1 = EuRoC cam0 (752 × 480); range(1): render threads;
// range(2): 1 = images, 0 = feature frames (the baseline).
void BM_CameraFrame(benchmark::State& state) {
  const bool euroc = state.range(0) == 1;
  const std::string intrinsics =
      euroc ? ", truth: {cam0: {intrinsics: {fx: 458.654, fy: 457.296, cx: 367.215, cy: 248.375, width: 752, "
              "height: 480, distortion: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]}}}"
            : "";
  const std::string output = state.range(2) == 1 ? "images" : "features";
  auto source = std::make_unique<vilog::sim::SimSource>();
  source->configure(YAML::Load("{scenario: urban, duration_s: 1200, start_s: 40, camera: {output: " + output +
                               ", render_threads: " + std::to_string(state.range(1)) + "}" + intrinsics + "}"),
                    vilog::PluginContext{"source", "source", "", nullptr});
  vilog::SourceContext context;
  context.sensors.push_back(vilog::SensorRequest{"cam0", "camera", "", YAML::Node()});
  source->open(context);
  vilog::Measurement m;
  for (auto _ : state) benchmark::DoNotOptimize(source->next(m));
  state.counters["frames_per_s"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CameraFrame)
    ->ArgNames({"euroc", "threads", "images"})
    ->Args({0, 1, 1})
    ->Args({0, 2, 1})
    ->Args({1, 1, 1})
    ->Args({1, 2, 1})
    ->Args({0, 1, 0})
    ->Args({1, 1, 0})
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
