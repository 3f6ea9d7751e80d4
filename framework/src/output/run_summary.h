#pragma once
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "eval/accuracy.h"
#include "vilog/sensor_plugin.h"

namespace vilog::kernel {

/// Everything summary.json holds.
///   accuracy        set when the run had ground truth (computeAccuracy of trajectory.tum).
///   accuracy_error  set instead when the ground truth was given but the metrics could not be
///                   computed (nothing associated, degenerate alignment): the message.
///   windows, keyframes  solved windows; poses in trajectory.tum.
///   backend_ms_*    per-window backend time statistics (nullopt without windows).
///   data_duration_s, wall_s  the data's time span and the whole process's wall time.
///   peak_rss_mb     peak resident set size, MiB (nullopt when unknown).
///   calibration     the last window's ReportValues (empty without windows);
///   calib_rank, calib_min_eigenvalue  the last window's Λ_θ figures (rank -1: none estimated).
///   topology_counts windows per topology string.
struct RunSummary {
  std::optional<eval::AccuracyMetrics> accuracy;
  std::optional<std::string> accuracy_error;
  std::int64_t windows = 0;
  std::size_t keyframes = 0;
  std::optional<double> backend_ms_median;
  std::optional<double> backend_ms_p99;
  std::optional<double> backend_ms_mean;
  std::optional<double> backend_ms_max;
  double data_duration_s = 0.0;
  double wall_s = 0.0;
  std::optional<double> peak_rss_mb;
  std::vector<ReportValue> calibration;
  int calib_rank = -1;
  double calib_min_eigenvalue = 0.0;
  std::map<std::string, std::int64_t> topology_counts;
};

/// The metric keys: present only when ground truth was given (their values null, and
/// `accuracy_error` added, when the metrics could not be computed). Everything else in
/// summary.json is the same with and without ground truth.
inline const std::vector<std::string>& summaryMetricKeys() {
  static const std::vector<std::string> keys = {"ate_m", "are_deg", "ate_m_noalign",
                                                "matched_poses", "accuracy_error"};
  return keys;
}

/// summary.json's text: one JSON object, keys in this fixed order —
///   [ate_m, are_deg, ate_m_noalign, matched_poses, [accuracy_error]]   (with ground truth only)
///   windows, keyframes, backend_ms_median, backend_ms_p99, backend_ms_mean, backend_ms_max,
///   data_duration_s, wall_s, realtime_factor (= data_duration_s / wall_s), peak_rss_mb,
///   calib_rank, calib_min_eigenvalue,
///   calibration      {key: [values...]} in the order reported (a repeated key: the first),
///   topology_counts  {topology: windows} in string order.
/// Numbers as shortest round-trip text; anything unknown or not finite (no windows, wall_s 0)
/// is null. Ends with a newline.
std::string formatSummaryJson(const RunSummary& summary);

}  // namespace vilog::kernel
