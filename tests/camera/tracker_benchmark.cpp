// Google Benchmark: FeatureTracker::track per frame (KLT forward and backward, RANSAC F and H,
// the spreading mask, new corners) on the graf sequence (graf_sequence.h) resized to EuRoC
// cam0's 752 × 480 and to the i2Nav camera's 1600 × 1200, 150 features, default options. The
// frames run 0 … 30 … 0 … so that consecutive frames are always neighbours on the path.
// BM_DetectOnly (the first frame of a sequence, corners only) is the baseline in the same run.
// BM_TrackRendered: the same on the simulator's rendered frames (rendered_sequence.h: mav in
// flight, 30 frames from 40 s at 10 Hz, at EuRoC cam0's 752 × 480 radtan intrinsics and the
// i2Nav camera's 1600 × 1200), rendered once before the timing.
//   cmake --build <build> --target camera_tracker_benchmark
//   <build>/bin/camera_tracker_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <map>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "feature_tracker.h"
#include "graf_sequence.h"
#include "rendered_sequence.h"

namespace {

using namespace vilog;
using namespace vilog::camera;

std::vector<Image> sequence(int width, int height) {
  const cv::Mat graf = testing::loadGray("graf1.png");
  cv::Mat resized;
  cv::resize(graf, resized, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  const std::vector<cv::Matx33d> path = testing::grafPath(30, double(width) / graf.cols, double(height) / graf.rows);
  std::vector<Image> frames;
  for (std::size_t k = 0; k < path.size(); ++k) {
    frames.push_back(testing::toImage(testing::warp(resized, path[k], resized.size()), 0));
  }
  return frames;
}

void BM_TrackFrame(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0)), height = static_cast<int>(state.range(1));
  cv::setNumThreads(static_cast<int>(state.range(2)));
  std::vector<Image> frames = sequence(width, height);
  FeatureTrackerOptions options;
  options.max_features = 150;
  FeatureTracker tracker(testing::pinholeCamera(width, height, 0.75 * width), options);
  const int n = static_cast<int>(frames.size());
  long frame = 0;
  double features = 0.0;
  tracker.track(frames[0]);
  for (auto _ : state) {
    ++frame;
    const long phase = frame % (2 * (n - 1));
    Image& image = frames[static_cast<std::size_t>(phase < n ? phase : 2 * (n - 1) - phase)];
    image.stamp = fromSeconds(0.05 * frame);
    const FeatureFrame out = tracker.track(image);
    features += out.features.size();
    benchmark::DoNotOptimize(out.features.data());
  }
  state.counters["features"] = features / std::max<long>(1, frame);
}
// The third argument: OpenCV's threads (1: the tracker alone on one core, as it runs beside the
// estimator; 0 would be OpenCV's default, every core).
BENCHMARK(BM_TrackFrame)->Args({752, 480, 1})->Args({1600, 1200, 1})->Args({752, 480, 2})->Unit(benchmark::kMillisecond);

// Rendered once per size for all the runs of the benchmark.
const testing::RenderedSequence& rendered(int width) {
  static std::map<int, testing::RenderedSequence> cache;
  auto it = cache.find(width);
  if (it == cache.end()) {
    const PinholeRadtan K = width == 752 ? testing::eurocCam0() : testing::i2navCamera();
    it = cache.emplace(width, testing::renderSequence("{scenario: mav, duration_s: 60, start_s: 40, seed: 1, "
                                                      "camera: {output: images}}",
                                                      K, 30))
             .first;
  }
  return it->second;
}

void BM_TrackRendered(benchmark::State& state) {
  cv::setNumThreads(1);
  const testing::RenderedSequence& seq = rendered(static_cast<int>(state.range(0)));
  std::vector<Image> frames = seq.frames;
  FeatureTrackerOptions options;
  options.max_features = 150;
  FeatureTracker tracker(seq.camera, options);
  const int n = static_cast<int>(frames.size());
  long frame = 0;
  double features = 0.0;
  frames[0].stamp = fromSeconds(0.0);  // the loop's stamps count up from here
  tracker.track(frames[0]);
  for (auto _ : state) {
    ++frame;
    const long phase = frame % (2 * (n - 1));
    Image& image = frames[static_cast<std::size_t>(phase < n ? phase : 2 * (n - 1) - phase)];
    image.stamp = fromSeconds(0.1 * frame);
    const FeatureFrame out = tracker.track(image);
    features += out.features.size();
    benchmark::DoNotOptimize(out.features.data());
  }
  state.counters["features"] = features / std::max<long>(1, frame);
}
// The argument: the width (752: EuRoC cam0, 1600: the i2Nav camera); one OpenCV thread.
BENCHMARK(BM_TrackRendered)->Arg(752)->Arg(1600)->Unit(benchmark::kMillisecond);

void BM_DetectOnly(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0)), height = static_cast<int>(state.range(1));
  cv::setNumThreads(1);
  const std::vector<Image> frames = sequence(width, height);
  FeatureTrackerOptions options;
  options.max_features = 150;
  FeatureTracker tracker(testing::pinholeCamera(width, height, 0.75 * width), options);
  for (auto _ : state) {
    tracker.reset();
    benchmark::DoNotOptimize(tracker.track(frames[15]).features.data());
  }
}
BENCHMARK(BM_DetectOnly)->Args({752, 480})->Args({1600, 1200})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
