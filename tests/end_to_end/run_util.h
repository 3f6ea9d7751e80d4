#pragma once
// Shared by the end-to-end tests: running the built `vilog`, reading its text outputs (TUM
// trajectories, CSV) and the simulator's truth.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <regex>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vilog::e2e {

namespace fs = std::filesystem;

// Runs the built `vilog` with `args`; stdout and stderr (the log) go to `output`.
// Returns the exit code, or -1 if the program could not be started or did not exit.
inline int runVilog(const std::string& args, std::string* output) {
  const std::string command = std::string(VILOG_EXECUTABLE) + " " + args + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return -1;
  std::array<char, 4096> buffer{};
  std::string text;
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) text.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  if (output != nullptr) *output = text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::vector<std::string> readLines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

inline std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream ss(line);
  for (std::string field; std::getline(ss, field, ',');) fields.push_back(field);
  return fields;
}

// "1700000121.370000000" -> 1700000121370000000 ns, exactly (no round trip through a double, so
// that a stamp from the log matches a stamp from a CSV file). Nine fraction digits at most.
inline std::int64_t secondsTextToNs(const std::string& text) {
  const std::size_t dot = text.find('.');
  const std::int64_t whole = std::stoll(text.substr(0, dot));
  std::string fraction = dot == std::string::npos ? "" : text.substr(dot + 1);
  fraction.resize(9, '0');
  return whole * 1000000000LL + std::stoll(fraction);
}

inline double nsToSeconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

// One pose line of a TUM file: stamp, position and the 7 raw numbers (for the finiteness check).
struct TumPose {
  std::int64_t stamp_ns = 0;
  Eigen::Vector3d p_w_b = Eigen::Vector3d::Zero();
  std::array<double, 7> values{};
};

// A TUM trajectory (`t tx ty tz qx qy qz qw`, `#` lines skipped). A line that does not have eight
// numbers fails the calling test.
inline std::vector<TumPose> readTum(const fs::path& p) {
  std::vector<TumPose> poses;
  for (const std::string& line : readLines(p)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string stamp;
    ss >> stamp;
    TumPose pose;
    pose.stamp_ns = secondsTextToNs(stamp);
    for (double& v : pose.values) {
      std::string word;
      ss >> word;
      v = word.empty() ? std::nan("") : std::strtod(word.c_str(), nullptr);
    }
    pose.p_w_b = Eigen::Vector3d(pose.values[0], pose.values[1], pose.values[2]);
    poses.push_back(pose);
  }
  return poses;
}

// Ground-truth position at `stamp_ns`, linear between the two surrounding truth samples (100 Hz;
// the keyframe stamps fall on samples, the interpolation only covers odd stamps).
inline std::optional<Eigen::Vector3d> truthAt(const std::vector<TumPose>& truth, std::int64_t stamp_ns) {
  const auto it = std::lower_bound(truth.begin(), truth.end(), stamp_ns,
                                   [](const TumPose& a, std::int64_t t) { return a.stamp_ns < t; });
  if (it == truth.end()) return std::nullopt;
  if (it->stamp_ns == stamp_ns) return it->p_w_b;
  if (it == truth.begin()) return std::nullopt;
  const TumPose& a = *(it - 1);
  const double s = static_cast<double>(stamp_ns - a.stamp_ns) /
                   static_cast<double>(it->stamp_ns - a.stamp_ns);
  return a.p_w_b + s * (it->p_w_b - a.p_w_b);
}

// A TUM pose as an isometry.
inline Eigen::Isometry3d isometryOf(const TumPose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = p.p_w_b;
  T.linear() = Eigen::Quaterniond(p.values[6], p.values[3], p.values[4], p.values[5])
                   .normalized()
                   .toRotationMatrix();
  return T;
}

// Drift: the position error of the estimated keyframe nearest to `t_s` after the truth's start,
// the estimate anchored at its first keyframe's true pose (position and rotation; the truth's
// 100 Hz sample at that stamp). NaN when the files do not allow it. `at_s` (optional) gets the
// chosen keyframe's time after the truth's start.
inline double anchoredDriftAt(const std::vector<TumPose>& est, const std::vector<TumPose>& truth,
                              double t_s, double* at_s = nullptr) {
  if (est.empty() || truth.empty()) return std::nan("");
  const TumPose* g0 = nullptr;
  for (const TumPose& g : truth) {
    if (g.stamp_ns == est.front().stamp_ns) g0 = &g;
  }
  if (g0 == nullptr) return std::nan("");
  const Eigen::Isometry3d T_anchor = isometryOf(*g0) * isometryOf(est.front()).inverse();
  const std::int64_t t_ns = truth.front().stamp_ns + static_cast<std::int64_t>(t_s * 1e9);
  const TumPose* nearest = &est.front();
  for (const TumPose& e : est) {
    if (std::llabs(e.stamp_ns - t_ns) < std::llabs(nearest->stamp_ns - t_ns)) nearest = &e;
  }
  const std::optional<Eigen::Vector3d> p_true = truthAt(truth, nearest->stamp_ns);
  if (!p_true) return std::nan("");
  if (at_s != nullptr) *at_s = nsToSeconds(nearest->stamp_ns - truth.front().stamp_ns);
  return (T_anchor * nearest->p_w_b - *p_true).norm();
}

// The length of the true path between two stamps (100 Hz samples).
inline double pathLength(const std::vector<TumPose>& truth, std::int64_t from_ns, std::int64_t to_ns) {
  double length = 0.0;
  const TumPose* previous = nullptr;
  for (const TumPose& g : truth) {
    if (g.stamp_ns < from_ns || g.stamp_ns > to_ns) continue;
    if (previous != nullptr) length += (g.p_w_b - previous->p_w_b).norm();
    previous = &g;
  }
  return length;
}

// `vilog run` and `vilog sim` of one config with the same `--set`s into <tmp>/<name>_<pid>/run
// and /data: the estimate and the truth it is scored against.
struct RunAndTruth {
  fs::path root;
  std::string run_log, sim_log;
  int run_status = -1, sim_status = -1;
};
// `sim_sets` go to the simulation only (`--set sensors.lidar0=null`: the truth without the
// sweeps, which the route does not depend on).
inline RunAndTruth runAndSimulate(const std::string& name, const std::string& config, const std::string& sets,
                                  const std::string& sim_sets = "") {
  RunAndTruth r;
  r.root = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(r.root);
  fs::create_directories(r.root);
  r.run_status = runVilog("run " + config + " " + sets + " --out " + (r.root / "run").string(), &r.run_log);
  r.sim_status = runVilog("sim " + config + " " + sets + " " + sim_sets + " --out " + (r.root / "data").string(),
                          &r.sim_log);
  return r;
}

// The run's drift at t_s (anchoredDriftAt) and the true path length to there; `finite` says
// whether every written position is finite (an estimate with NaN has no drift to speak of).
struct DriftOfRun {
  bool finite = false;
  std::size_t poses = 0;
  double drift_m = std::nan(""), distance_m = 0.0, at_s = 0.0;
};
inline DriftOfRun driftOfRun(const RunAndTruth& run, double t_s) {
  DriftOfRun d;
  const std::vector<TumPose> est = readTum(run.root / "run" / "trajectory.tum");
  const std::vector<TumPose> truth = readTum(run.root / "data" / "groundtruth.tum");
  d.poses = est.size();
  d.finite = !est.empty() && std::all_of(est.begin(), est.end(), [](const TumPose& p) { return p.p_w_b.allFinite(); });
  if (!d.finite || truth.empty()) return d;
  d.drift_m = anchoredDriftAt(est, truth, t_s, &d.at_s);
  d.distance_m = pathLength(truth, est.front().stamp_ns, truth.front().stamp_ns + static_cast<std::int64_t>(d.at_s * 1e9));
  return d;
}

// The rows of a topology.csv whose newest keyframe is at least `after_s` after the first row's
// (the static start excluded), as maps of column name to text.
inline std::vector<std::vector<std::pair<std::string, std::string>>> topologyRowsAfter(const fs::path& csv,
                                                                                       double after_s) {
  std::vector<std::vector<std::pair<std::string, std::string>>> out;
  const std::vector<std::string> rows = readLines(csv);
  if (rows.size() < 2) return out;
  const std::vector<std::string> header = splitCsv(rows.front());
  const auto stamp = static_cast<std::size_t>(std::find(header.begin(), header.end(), "newest_stamp") - header.begin());
  if (stamp >= header.size()) return out;
  const std::int64_t t0 = secondsTextToNs(splitCsv(rows[1])[stamp]);
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const std::vector<std::string> row = splitCsv(rows[r]);
    if (row.size() <= stamp || nsToSeconds(secondsTextToNs(row[stamp]) - t0) < after_s) continue;
    std::vector<std::pair<std::string, std::string>> named;
    for (std::size_t c = 0; c < header.size(); ++c) named.emplace_back(header[c], c < row.size() ? row[c] : "");
    out.push_back(std::move(named));
  }
  return out;
}
inline std::string columnOf(const std::vector<std::pair<std::string, std::string>>& row, const std::string& name) {
  for (const auto& [key, value] : row) {
    if (key == name) return value;
  }
  return "";
}

// Position error of one estimated pose against the truth (no alignment: the estimate is in the
// ENU frame of the simulator's origin once GNSS has aligned the heading).
inline double positionError(const std::vector<TumPose>& truth, const TumPose& pose) {
  const std::optional<Eigen::Vector3d> p = truthAt(truth, pose.stamp_ns);
  return p ? (pose.p_w_b - *p).norm() : std::nan("");
}

// Stamps of the fixes of a GNSS stream file (`stamp_ns,...` after the header).
inline std::vector<std::int64_t> readFixStamps(const fs::path& p) {
  std::vector<std::int64_t> stamps;
  const std::vector<std::string> lines = readLines(p);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty() || lines[i][0] == '#') continue;
    stamps.push_back(std::stoll(splitCsv(lines[i]).at(0)));
  }
  return stamps;
}

// Keyframe stamps of the GNSS factors the graph culled, from the `-v` log lines
// `window W: culled factor F of 'gnss0' (modality 'G', keyframe K at t = S s, D = ..., dim 3)`.
// A GNSS factor sits on a keyframe at its fix's time, so S is the fix stamp.
inline std::set<std::int64_t> culledGnssStamps(const std::string& log, const std::string& sensor) {
  static const std::regex kCulled(
      R"(culled factor [0-9]+ of '([^']+)' \(modality 'G', keyframe [0-9]+ at t = ([0-9.]+) s)");
  std::set<std::int64_t> stamps;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), kCulled);
       it != std::sregex_iterator(); ++it) {
    if ((*it)[1] == sensor) stamps.insert(secondsTextToNs((*it)[2]));
  }
  return stamps;
}

// One row of a run's culling.csv (framework/src/output/culling_table.h): a factor the policy
// removed, with the blocks it touched and, for those anchored at a keyframe, that keyframe's
// stamp.
struct CulledRow {
  std::int64_t window = 0;
  std::string sensor;
  char modality = 0;
  std::int64_t keyframe = -1;
  std::int64_t keyframe_stamp_ns = 0;
  double d2 = 0.0;
  bool frame_degraded = false;
  std::vector<std::pair<std::string, std::optional<std::int64_t>>> blocks;  // name, anchor stamp
};
inline std::vector<CulledRow> readCulling(const fs::path& p) {
  std::vector<CulledRow> rows;
  const std::vector<std::string> lines = readLines(p);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = splitCsv(lines[i]);
    if (f.size() < 9) continue;
    CulledRow r;
    r.window = std::stoll(f[0]);
    r.sensor = f[2];
    r.modality = f[3].empty() ? 0 : f[3][0];
    r.keyframe = f[4].empty() ? -1 : std::stoll(f[4]);
    r.keyframe_stamp_ns = f[5].empty() ? 0 : secondsTextToNs(f[5]);
    r.d2 = std::strtod(f[6].c_str(), nullptr);
    r.frame_degraded = f[8] == "1";
    std::stringstream ss(f.size() > 9 ? f[9] : "");
    for (std::string b; ss >> b;) {
      const std::size_t at = b.find('@');
      if (at == std::string::npos) {
        r.blocks.emplace_back(b, std::nullopt);
      } else {
        r.blocks.emplace_back(b.substr(0, at), secondsTextToNs(b.substr(at + 1)));
      }
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

// One row of a simulated stream's fault list (`<sensor>_faults.csv`, docs/dataset_format.md).
struct FaultRow {
  std::int64_t stamp_ns = 0;
  std::string kind;
  std::vector<std::uint64_t> ids;
};
inline std::vector<FaultRow> readFaults(const fs::path& p) {
  std::vector<FaultRow> rows;
  const std::vector<std::string> lines = readLines(p);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].empty() || lines[i][0] == '#' || lines[i].rfind("stamp_ns", 0) == 0) continue;
    const std::vector<std::string> f = splitCsv(lines[i]);
    if (f.size() < 2) continue;
    FaultRow r;
    r.stamp_ns = std::stoll(f[0]);
    r.kind = f[1];
    std::stringstream ss(f.size() > 2 ? f[2] : "");
    for (std::string id; ss >> id;) r.ids.push_back(std::stoull(id));
    rows.push_back(std::move(r));
  }
  return rows;
}

inline constexpr double kStartS = 1700000000.0;  // the simulator's default start_time_s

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

// The per-window estimates of a calibration series (calibrationSeries) from `after_s` on against
// their truth: how many, their mean and their RMSE about the truth; `nonfinite_at` is the time of
// the first estimate that is not finite (then the figures are not computed).
struct SeriesAgainstTruth {
  int n = 0;
  double mean = 0.0, rmse = 0.0;
  std::optional<double> nonfinite_at;
};
inline SeriesAgainstTruth seriesAgainstTruth(const std::vector<std::pair<double, double>>& series, double truth,
                                             double after_s) {
  SeriesAgainstTruth r;
  double sum = 0.0, sum_sq = 0.0;
  for (const auto& [t, value] : series) {
    if (!std::isfinite(value)) {
      r.nonfinite_at = t;
      return r;
    }
    if (t < after_s) continue;
    sum += value;
    sum_sq += (value - truth) * (value - truth);
    ++r.n;
  }
  if (r.n > 0) {
    r.mean = sum / r.n;
    r.rmse = std::sqrt(sum_sq / r.n);
  }
  return r;
}

}  // namespace vilog::e2e
