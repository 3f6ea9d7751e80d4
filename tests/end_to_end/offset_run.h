#pragma once
// The camera offset runs of the end-to-end tests: `vilog run` with the trigger jitter off, and
// the per-window offset estimates of its calibration.csv.
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include "run_util.h"

namespace vilog::e2e {

inline constexpr double kStartS = 1700000000.0;  // the simulator's default start_time_s

// The offsets' random walk of these runs, s/√s: the step and the accuracy sweep use the same one
// (the rule). Not the plugin's default 3e-4: that one gives urban VI its lower drift
// (docs/benchmarks.md, camera plugin), this one the steadier offset.
inline constexpr double kOffsetRandomWalk = 1e-4;

// (seconds after the data start, value) of one calibration.csv column, a row a window.
inline std::vector<std::pair<double, double>> calibrationSeries(const fs::path& csv, const std::string& column) {
  std::vector<std::pair<double, double>> out;
  const std::vector<std::string> rows = readLines(csv);
  if (rows.size() < 2) return out;
  const std::vector<std::string> header = splitCsv(rows.front());
  std::size_t stamp = header.size(), value = header.size();
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (header[c] == "newest_stamp") stamp = c;
    if (header[c] == column) value = c;
  }
  if (stamp == header.size() || value == header.size()) return out;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const std::vector<std::string> row = splitCsv(rows[r]);
    if (row.size() <= std::max(stamp, value) || row[value].empty()) continue;
    out.emplace_back(nsToSeconds(secondsTextToNs(row[stamp])) - kStartS, std::stod(row[value]));
  }
  return out;
}

struct OffsetRun {
  int status = -1;
  std::string log;
  std::vector<std::pair<double, double>> dt;  // cam0.dt_s per window
};

inline OffsetRun runOffset(const std::string& name, const std::string& config, const std::string& sets) {
  const fs::path root = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(root);
  OffsetRun r;
  r.status = runVilog("run " + std::string(VILOG_SOURCE_DIR) + "/configs/sim/" + config + " " + sets +
                          " --set source.faults.camera.trigger_jitter_s=0 --set sensors.cam0.dt_random_walk_sigma=" +
                          std::to_string(kOffsetRandomWalk) + " --out " + root.string(),
                      &r.log);
  r.dt = calibrationSeries(root / "calibration.csv", "cam0.dt_s");
  fs::remove_all(root);
  return r;
}

}  // namespace vilog::e2e
