// Generation speed of the `sim` source: the 1200 s urban scenario with all four sensors streamed
// (as a run consumes it), and rays per second of the indexed caster against brute force.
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

}  // namespace

BENCHMARK_MAIN();
