#include "output/run_outputs.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "config/config_writer.h"
#include "eval/accuracy.h"
#include "eval/trajectory.h"
#include "output/calibration_table.h"
#include "output/culling_table.h"
#include "output/output_file.h"
#include "output/process_stats.h"
#include "output/run_summary.h"
#include "output/timing_statistics.h"
#include "output/timing_table.h"
#include "output/topology_table.h"
#include "output/tum_stream_writer.h"
#include "vilog/errors.h"

namespace vilog::kernel {
namespace {

namespace fs = std::filesystem;

// Creates the folder (and its parents), removes a stale summary.json and writes config.yaml;
// InputError naming the folder or file when that fails. Returns `dir`.
std::string prepareFolder(const std::string& dir, const YAML::Node& effective_config) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw InputError("cannot create the output folder '" + dir + "'" +
                     (ec ? ": " + ec.message() : std::string(": not a folder")));
  }
  // A summary.json of an earlier run in this folder must not pass for this run's.
  const fs::path summary = fs::path(dir) / "summary.json";
  fs::remove(summary, ec);
  if (ec) throw InputError("cannot remove the old '" + summary.string() + "': " + ec.message());
  writeEffectiveConfig(effective_config, (fs::path(dir) / "config.yaml").string());
  return dir;
}

std::string inFolder(const std::string& dir, const char* name) {
  return (fs::path(dir) / name).string();
}

eval::Trajectory toTrajectory(const std::vector<GroundTruthPose>& ground_truth) {
  eval::Trajectory trajectory;
  trajectory.reserve(ground_truth.size());
  for (const GroundTruthPose& pose : ground_truth) trajectory.push_back({pose.stamp, pose.T_w_b});
  std::stable_sort(trajectory.begin(), trajectory.end(),
                   [](const eval::StampedPose& a, const eval::StampedPose& b) { return a.t < b.t; });
  return trajectory;
}

}  // namespace

struct RunOutputs::Impl {
  Impl(const std::string& folder, const YAML::Node& effective_config)
      : dir(prepareFolder(folder, effective_config)),
        trajectory(inFolder(dir, "trajectory.tum")),
        realtime(inFolder(dir, "trajectory_realtime.tum")),
        calibration(inFolder(dir, "calibration.csv")),
        topology(inFolder(dir, "topology.csv")),
        culling(inFolder(dir, "culling.csv")),
        timing(inFolder(dir, "timing.csv")) {}

  void flushAll() {
    trajectory.flush();
    realtime.flush();
    calibration.flush();
    topology.flush();
    culling.flush();
    timing.flush();
  }

  void closeAll() {
    trajectory.close();
    realtime.close();
    calibration.close();
    topology.close();
    culling.close();
    timing.close();
  }

  void requireOpen(const char* what) const {
    if (finished) throw std::logic_error(std::string("RunOutputs::") + what + " after finish()");
  }

  std::string dir;
  TumStreamWriter trajectory;
  TumStreamWriter realtime;
  CalibrationTable calibration;
  TopologyTable topology;
  CullingTable culling;
  TimingTable timing;

  /// Keyframes that left the window, in the current world frame, written by finish().
  std::vector<KeyframeEstimate> smoothed;
  std::int64_t windows = 0;
  std::vector<double> backend_ms;
  std::map<std::string, std::int64_t> topology_counts;
  std::vector<ReportValue> last_calibration;
  int last_calib_rank = -1;
  double last_calib_min_eigenvalue = 0.0;
  bool finished = false;
};

RunOutputs::RunOutputs(const std::string& dir, const YAML::Node& effective_config)
    : impl_(std::make_unique<Impl>(dir, effective_config)) {}

RunOutputs::~RunOutputs() = default;

void RunOutputs::addWindow(const WindowRecord& record) {
  Impl& m = *impl_;
  m.requireOpen("addWindow");
  // The pose is checked first: a refused window leaves no row in any file.
  m.realtime.write(record.newest);
  m.calibration.add(record);
  m.topology.add(record);
  m.culling.add(record);
  m.timing.add(record);
  ++m.windows;
  m.backend_ms.push_back(record.backend_ms);
  ++m.topology_counts[record.topology];
  m.last_calibration = record.calibration;
  m.last_calib_rank = record.calib_rank;
  m.last_calib_min_eigenvalue = record.calib_min_eigenvalue;
  m.flushAll();
}

void RunOutputs::addMarginalized(const KeyframeEstimate& keyframe) {
  impl_->requireOpen("addMarginalized");
  if (!keyframe.T_w_b.p.allFinite() || !keyframe.T_w_b.q.coeffs().allFinite()) {
    throw std::runtime_error("non-finite pose of keyframe " + std::to_string(keyframe.id) +
                             " at " + formatSeconds(keyframe.stamp));
  }
  if (!impl_->smoothed.empty() && keyframe.stamp < impl_->smoothed.back().stamp) {
    throw std::runtime_error("keyframe " + std::to_string(keyframe.id) + " at " +
                             formatSeconds(keyframe.stamp) + " leaves the window before " +
                             formatSeconds(impl_->smoothed.back().stamp) +
                             ", which already left: trajectory.tum must be in time order");
  }
  impl_->smoothed.push_back(keyframe);
}

void RunOutputs::transformWorld(const Pose& T_new_old) {
  impl_->requireOpen("transformWorld");
  for (KeyframeEstimate& k : impl_->smoothed) k.T_w_b = T_new_old * k.T_w_b;
}

std::optional<eval::AccuracyMetrics> RunOutputs::finish(const std::vector<KeyframeEstimate>& last_window,
                                                       const RunTotals& totals,
                                                       const std::optional<std::vector<GroundTruthPose>>& ground_truth) {
  Impl& m = *impl_;
  m.requireOpen("finish");
  m.finished = true;
  for (const KeyframeEstimate& keyframe : m.smoothed) m.trajectory.write(keyframe);
  for (const KeyframeEstimate& keyframe : last_window) m.trajectory.write(keyframe);
  m.closeAll();

  RunSummary summary;
  if (ground_truth) {
    // The metrics of the file as written, as `vilog eval trajectory.tum GT` computes them.
    try {
      summary.accuracy = eval::computeAccuracy(eval::readTumTrajectory(m.trajectory.path()),
                                               toTrajectory(*ground_truth));
    } catch (const InputError& e) {
      summary.accuracy_error = e.what();
    } catch (const std::invalid_argument& e) {
      summary.accuracy_error = e.what();
    }
  }
  summary.windows = m.windows;
  summary.keyframes = m.trajectory.size();
  if (const std::optional<TimingStatistics> stats = computeTimingStatistics(m.backend_ms)) {
    summary.backend_ms_median = stats->median;
    summary.backend_ms_p99 = stats->p99;
    summary.backend_ms_mean = stats->mean;
    summary.backend_ms_max = stats->max;
  }
  summary.data_duration_s = totals.data_duration_s;
  summary.wall_s = totals.wall_s;
  summary.peak_rss_mb = peakRssMegabytes();
  summary.calibration = m.last_calibration;
  summary.calib_rank = m.last_calib_rank;
  summary.calib_min_eigenvalue = m.last_calib_min_eigenvalue;
  summary.topology_counts = m.topology_counts;

  OutputFile file(inFolder(m.dir, "summary.json"));
  file.append(formatSummaryJson(summary));
  file.close();
  return summary.accuracy;
}

}  // namespace vilog::kernel
