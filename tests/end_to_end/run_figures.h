// One `vilog run` of a shipped config and the accuracy figures of its summary.json.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "run_util.h"

namespace vilog::e2e {

struct RunFigures {
  int status = -1;
  std::string log;
  YAML::Node summary;  // summary.json (when the run succeeded)
  double ate_m = std::nan("");
  double are_deg = std::nan("");
};

// `vilog run configs/sim/<config> <sets> --out <out>`.
inline RunFigures runConfig(const std::string& config, const std::string& sets, const fs::path& out) {
  RunFigures r;
  r.status = runVilog("run " + std::string(VILOG_SOURCE_DIR) + "/configs/sim/" + config + " " + sets + " --out " +
                          out.string(),
                      &r.log);
  if (r.status != 0) return r;
  r.summary = YAML::LoadFile((out / "summary.json").string());
  r.ate_m = r.summary["ate_m"].as<double>();
  r.are_deg = r.summary["are_deg"].as<double>();
  return r;
}

// The GNSS lever arm estimated as the config ships it against the same guess held
// (`sensors.gnss0.estimate_lever_arm=false`), seeds 1 … n: each seed's figures, and their means.
struct LeverArmSeeds {
  std::vector<RunFigures> estimated, held;
  double ate_estimated = 0.0, ate_held = 0.0, are_estimated = 0.0, are_held = 0.0;  // means
  bool all_ran = true;
};
inline LeverArmSeeds leverArmEstimatedAgainstHeld(const std::string& config, int seeds, const fs::path& root) {
  LeverArmSeeds r;
  for (int seed = 1; seed <= seeds; ++seed) {
    const std::string tag = "seed" + std::to_string(seed);
    const std::string sets = "--set source.seed=" + std::to_string(seed);
    r.estimated.push_back(runConfig(config, sets, root / (tag + "_estimated")));
    r.held.push_back(runConfig(config, sets + " --set sensors.gnss0.estimate_lever_arm=false", root / (tag + "_held")));
    r.all_ran = r.all_ran && r.estimated.back().status == 0 && r.held.back().status == 0;
    r.ate_estimated += r.estimated.back().ate_m / seeds;
    r.ate_held += r.held.back().ate_m / seeds;
    r.are_estimated += r.estimated.back().are_deg / seeds;
    r.are_held += r.held.back().are_deg / seeds;
  }
  return r;
}

}  // namespace vilog::e2e
