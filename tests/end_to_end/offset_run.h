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

// The offsets' random walk of these runs, s/√s: the step and the accuracy sweep use the same one
// (the rule). Not the plugin's default 3e-4: that one gives urban VI its lower drift
// (docs/benchmarks.md, camera plugin), this one the steadier offset.
inline constexpr double kOffsetRandomWalk = 1e-4;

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
