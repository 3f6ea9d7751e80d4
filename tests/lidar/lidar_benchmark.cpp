// Google Benchmark of the LiDAR front end per sweep (rings from elevation, voxel filter, plane
// points) on the real scans and on a synthetic 16 × 1024 sweep; the arguments are the plane-point
// stride (1: every voxel point is a candidate, 4: every fourth). Run:
//   ./build/bin/lidar_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "front_end.h"
#include "lidar_test_scene.h"
#include "plane_points.h"
#include "ring_from_elevation.h"
#include "scan_files.h"
#include "voxel_filter.h"

namespace vilog::lidar {
namespace {

// rings: derive them from elevation (data without rings), or nullptr: the cloud has them.
void runFrontEnd(benchmark::State& state, const PointCloud& raw, const RingFromElevationOptions* rings) {
  std::size_t planes = 0;
  FrontEndOptions options;
  if (rings) options.rings_from_elevation = *rings;
  options.planes.stride = static_cast<int>(state.range(0));
  options.planes.threads = static_cast<int>(state.range(1));
  for (auto _ : state) {
    const FrontEndSweep sweep = runFrontEnd(raw, options);
    planes = sweep.plane_points.size();
    benchmark::DoNotOptimize(planes);
  }
  state.counters["points"] = static_cast<double>(raw.points.size());
  state.counters["plane_points"] = static_cast<double>(planes);
  state.counters["stride"] = static_cast<double>(state.range(0));
  state.counters["threads"] = static_cast<double>(state.range(1));
  // Per input point: the figure to scale to a 16 × 1024 sweep.
  state.counters["per_point"] = benchmark::Counter(static_cast<double>(raw.points.size()),
                                                   benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_FrontEndKitti(benchmark::State& state) {
  static const PointCloud raw = readKittiBin(test::sharedData("lidar/kitti_hdl64_patchworkpp/000000.bin"));
  const RingFromElevationOptions rings = test::kittiRingOptions();
  runFrontEnd(state, raw, &rings);
}
BENCHMARK(BM_FrontEndKitti)->Args({1, 1})->Args({1, 0})->Args({4, 1})->Args({4, 0})->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

void BM_FrontEndFastGicp(benchmark::State& state) {
  static const PointCloud raw = readPcd(test::sharedData("lidar/fast_gicp_pair/251370668.pcd"));
  const RingFromElevationOptions rings;
  runFrontEnd(state, raw, &rings);
}
BENCHMARK(BM_FrontEndFastGicp)->Args({1, 1})->Args({1, 0})->Args({4, 1})->Args({4, 0})->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

// A synthetic 16 × 1024 sweep of a box room (rings re-derived from elevation like real data).
void BM_FrontEndSynthetic16x1024(benchmark::State& state) {
  static const PointCloud raw = test::scanRoom(test::BoxRoom{}, Pose{}, test::beams(16, -15, 15), 1024, 0.01);
  const RingFromElevationOptions rings;
  runFrontEnd(state, raw, &rings);
}
BENCHMARK(BM_FrontEndSynthetic16x1024)->Args({1, 1})->Args({1, 0})->Args({4, 1})->Args({4, 0})->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

// The same sweep with its rings as the simulator gives them: voxel filter and plane points only.
void BM_FrontEndSynthetic16x1024WithRings(benchmark::State& state) {
  static const PointCloud raw = test::scanRoom(test::BoxRoom{}, Pose{}, test::beams(16, -15, 15), 1024, 0.01);
  runFrontEnd(state, raw, nullptr);
}
BENCHMARK(BM_FrontEndSynthetic16x1024WithRings)->Args({1, 1})->Args({1, 0})->Args({4, 1})->Args({4, 0})->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

}  // namespace
}  // namespace vilog::lidar
BENCHMARK_MAIN();
