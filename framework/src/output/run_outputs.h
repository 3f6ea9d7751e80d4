#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "eval/accuracy.h"
#include "output/window_record.h"
#include "vilog/measurements/ground_truth.h"

namespace vilog::kernel {

/// Whole-run figures that go into summary.json beside the metrics.
struct RunTotals {
  double data_duration_s = 0.0;
  double wall_s = 0.0;
};

/// Writes a run's output folder (DESIGN.md, `vilog run`): trajectory.tum (each keyframe's pose
/// as it leaves the window, then the last window's keyframes), trajectory_realtime.tum (the
/// newest estimate of each window), calibration.csv, topology.csv, culling.csv (every culled
/// factor), timing.csv, config.yaml and
/// summary.json (ate_m, are_deg, ate_m_noalign when ground truth is given; windows,
/// backend_ms_median, backend_ms_p99, data_duration_s, wall_s, realtime_factor, peak_rss_mb,
/// final calibration). Times in seconds with 9 decimals. Files are streamed as the run goes, so
/// a run stopped half way leaves valid files. Throws InputError when the folder is unwritable.
/// The exact formats are documented where they are written: tum_stream_writer.h (both
/// trajectories), calibration_table.h, topology_table.h, culling_table.h, timing_table.h, run_summary.h. A pose
/// that is not finite (or out of time order) is refused with std::runtime_error naming the
/// keyframe and its stamp (an internal failure), and nothing of it is written.
class RunOutputs {
 public:
  /// Creates `dir` if needed and writes `config.yaml` (the effective config) at once.
  RunOutputs(const std::string& dir, const YAML::Node& effective_config);
  ~RunOutputs();
  RunOutputs(const RunOutputs&) = delete;
  RunOutputs& operator=(const RunOutputs&) = delete;

  /// After each solved window.
  void addWindow(const WindowRecord& record);
  /// A keyframe leaving the window (marginalised): its smoothed pose goes to trajectory.tum.
  void addMarginalized(const KeyframeEstimate& keyframe);
  /// The estimator changed its world frame (x_new = T_new_old · x_old, the GNSS heading
  /// alignment): every keyframe already handed to addMarginalized is re-expressed, so that
  /// trajectory.tum is in one frame, the final one. (trajectory_realtime.tum keeps what an
  /// online user had at the time.) trajectory.tum is therefore written by finish().
  void transformWorld(const Pose& T_new_old);
  /// At the end: the last window's keyframes (oldest first), the totals, and the ground truth
  /// when the source has it (metrics only: nothing else may depend on it). Writes summary.json
  /// and returns its accuracy figures (none without ground truth or when they failed).
  std::optional<eval::AccuracyMetrics> finish(const std::vector<KeyframeEstimate>& last_window, const RunTotals& totals,
              const std::optional<std::vector<GroundTruthPose>>& ground_truth);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vilog::kernel
