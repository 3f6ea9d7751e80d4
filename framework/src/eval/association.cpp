#include "eval/association.h"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "vilog/errors.h"

namespace vilog::eval {
namespace {

std::vector<double> evoSeconds(const Trajectory& trajectory, const char* what) {
  std::vector<double> seconds;
  seconds.reserve(trajectory.size());
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    if (i > 0 && trajectory[i].t < trajectory[i - 1].t) {
      throw InputError(std::string("the ") + what + " stamps go back in time at pose " +
                       std::to_string(i) + " (" + formatSeconds(trajectory[i].t) + " s after " +
                       formatSeconds(trajectory[i - 1].t) + " s)");
    }
    seconds.push_back(toEvoSeconds(trajectory[i].t));
  }
  return seconds;
}

/// For each stamp of `from` (in order), the index into `into` of numpy's argmin |into - stamp|,
/// kept when the difference is within max_diff. `into` is non-decreasing (equal stamps allowed).
void matchNearest(const std::vector<double>& from, const std::vector<double>& into,
                  double max_diff, std::vector<std::size_t>& from_ids,
                  std::vector<std::size_t>& into_ids) {
  for (std::size_t i = 0; i < from.size(); ++i) {
    const double stamp = from[i];
    // |x - stamp| computed in floating point is non-increasing before `stamp` and non-decreasing
    // after it, so the minimum is at the last value below or the first value at/above it; argmin
    // returns the first index of the minimum, i.e. the first element of a run of equal values.
    const auto above = std::lower_bound(into.begin(), into.end(), stamp);
    std::size_t best = into.size();
    double best_diff = 0.0;
    if (above != into.begin()) {
      const auto below_first = std::lower_bound(into.begin(), above, *(above - 1));
      best = static_cast<std::size_t>(below_first - into.begin());
      best_diff = std::abs(*below_first - stamp);
    }
    if (above != into.end()) {
      const double diff = std::abs(*above - stamp);
      if (best == into.size() || diff < best_diff) {
        best = static_cast<std::size_t>(above - into.begin());
        best_diff = diff;
      }
    }
    if (best != into.size() && best_diff <= max_diff) {
      from_ids.push_back(i);
      into_ids.push_back(best);
    }
  }
}

}  // namespace

double toEvoSeconds(Timestamp t) {
  // Correct rounding of the exact decimal value: let strtod round the nine-decimal text.
  const std::uint64_t magnitude =
      t < 0 ? static_cast<std::uint64_t>(-(t + 1)) + 1 : static_cast<std::uint64_t>(t);
  char text[48];
  std::snprintf(text, sizeof(text), "%s%" PRIu64 ".%09" PRIu64, t < 0 ? "-" : "",
                magnitude / 1'000'000'000u, magnitude % 1'000'000'000u);
  return std::strtod(text, nullptr);
}

Association associateByTime(const Trajectory& estimate, const Trajectory& groundtruth,
                            double max_diff_s) {
  if (estimate.empty() || groundtruth.empty()) {
    throw InputError("cannot associate an empty trajectory by time");
  }
  const std::vector<double> est = evoSeconds(estimate, "estimate");
  const std::vector<double> ref = evoSeconds(groundtruth, "ground-truth");
  Association association;
  // evo: snd_longer = len(traj_est) > len(traj_ref); the shorter one searches the longer one.
  if (est.size() > ref.size()) {
    matchNearest(ref, est, max_diff_s, association.groundtruth_ids, association.estimate_ids);
  } else {
    matchNearest(est, ref, max_diff_s, association.estimate_ids, association.groundtruth_ids);
  }
  if (association.size() == 0) {
    char text[64];
    std::snprintf(text, sizeof(text), "%g", max_diff_s);
    throw InputError("found no matching time stamps between the estimate (" +
                     formatSeconds(estimate.front().t) + " .. " +
                     formatSeconds(estimate.back().t) + " s) and the ground truth (" +
                     formatSeconds(groundtruth.front().t) + " .. " +
                     formatSeconds(groundtruth.back().t) + " s) with max. time difference " +
                     text + " s");
  }
  return association;
}

Association associateByIndex(std::size_t num_estimate, std::size_t num_groundtruth) {
  if (num_estimate != num_groundtruth) {
    throw InputError("trajectories matched by index must have the same number of poses: the "
                     "estimate has " + std::to_string(num_estimate) + ", the ground truth " +
                     std::to_string(num_groundtruth));
  }
  Association association;
  association.estimate_ids.resize(num_estimate);
  for (std::size_t i = 0; i < num_estimate; ++i) association.estimate_ids[i] = i;
  association.groundtruth_ids = association.estimate_ids;
  return association;
}

Association associateByIndex(const Trajectory& estimate, const Trajectory& groundtruth) {
  return associateByIndex(estimate.size(), groundtruth.size());
}

Trajectory selectPoses(const Trajectory& trajectory, const std::vector<std::size_t>& ids) {
  Trajectory selected;
  selected.reserve(ids.size());
  for (const std::size_t id : ids) selected.push_back(trajectory.at(id));
  return selected;
}

PoseMatrices selectPoses(const PoseMatrices& poses, const std::vector<std::size_t>& ids) {
  PoseMatrices selected;
  selected.reserve(ids.size());
  for (const std::size_t id : ids) selected.push_back(poses.at(id));
  return selected;
}

}  // namespace vilog::eval
