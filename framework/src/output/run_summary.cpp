#include "output/run_summary.h"

#include <set>

#include "output/json_text.h"

namespace vilog::kernel {

std::string formatSummaryJson(const RunSummary& s) {
  JsonObject root;
  if (s.accuracy) {
    root.add("ate_m", jsonNumber(s.accuracy->ate_m))
        .add("are_deg", jsonNumber(s.accuracy->are_deg))
        .add("ate_m_noalign", jsonNumber(s.accuracy->ate_m_noalign))
        .add("matched_poses", std::to_string(s.accuracy->matched));
  } else if (s.accuracy_error) {
    root.add("ate_m", "null")
        .add("are_deg", "null")
        .add("ate_m_noalign", "null")
        .add("matched_poses", "null")
        .add("accuracy_error", jsonString(*s.accuracy_error));
  }
  const std::optional<double> realtime_factor =
      s.wall_s > 0.0 ? std::optional<double>(s.data_duration_s / s.wall_s) : std::nullopt;
  root.add("windows", std::to_string(s.windows))
      .add("keyframes", std::to_string(s.keyframes))
      .add("backend_ms_median", jsonNumber(s.backend_ms_median))
      .add("backend_ms_p99", jsonNumber(s.backend_ms_p99))
      .add("backend_ms_mean", jsonNumber(s.backend_ms_mean))
      .add("backend_ms_max", jsonNumber(s.backend_ms_max))
      .add("data_duration_s", jsonNumber(s.data_duration_s))
      .add("wall_s", jsonNumber(s.wall_s))
      .add("realtime_factor", jsonNumber(realtime_factor))
      .add("peak_rss_mb", jsonNumber(s.peak_rss_mb))
      .add("calib_rank", std::to_string(s.calib_rank))
      .add("calib_min_eigenvalue", jsonNumber(s.calib_min_eigenvalue));

  JsonObject calibration;
  std::set<std::string> seen;
  for (const ReportValue& value : s.calibration) {
    if (seen.insert(value.key).second) calibration.add(value.key, jsonArray(value.values));
  }
  root.add("calibration", calibration.text(1));

  JsonObject topologies;
  for (const auto& [topology, count] : s.topology_counts) {
    topologies.add(topology, std::to_string(count));
  }
  root.add("topology_counts", topologies.text(1));
  return root.text() + '\n';
}

}  // namespace vilog::kernel
