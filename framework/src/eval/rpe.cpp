#include "eval/rpe.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "vilog/errors.h"

namespace vilog::eval {
namespace {

std::string formatDelta(double delta) {
  char text[64];
  std::snprintf(text, sizeof(text), "%g", delta);
  return text;
}

}  // namespace

DeltaUnit parseDeltaUnit(const std::string& name) {
  if (name == "frames" || name == "f") return DeltaUnit::kFrames;
  if (name == "m" || name == "meters") return DeltaUnit::kMeters;
  throw std::invalid_argument("unknown delta unit '" + name + "' (expected frames or m)");
}

std::string deltaUnitName(DeltaUnit unit) {
  return unit == DeltaUnit::kFrames ? "frames" : "m";
}

IdPairs pairsByIndex(std::size_t num_poses, std::size_t delta, bool all_pairs) {
  IdPairs pairs;
  if (delta == 0) return pairs;
  if (all_pairs) {
    for (std::size_t i = 0; i + delta < num_poses; ++i) pairs.emplace_back(i, i + delta);
  } else {
    for (std::size_t i = 0; i + delta < num_poses; i += delta) pairs.emplace_back(i, i + delta);
  }
  return pairs;
}

IdPairs pairsByPath(const PoseMatrices& poses, double delta, double tol, bool all_pairs) {
  const auto position = [&poses](std::size_t k) -> Eigen::Vector3d {
    return poses[k].topRightCorner<3, 1>();
  };
  IdPairs pairs;
  const std::size_t n = poses.size();
  if (n < 2) return pairs;
  if (all_pairs) {
    // distances[k]: path length from pose 0 to pose k (evo's geometry.accumulated_distances).
    std::vector<double> distances(n, 0.0);
    double sum = 0.0;
    for (std::size_t k = 1; k < n; ++k) {
      sum += (position(k - 1) - position(k)).norm();
      distances[k] = sum;
    }
    for (std::size_t i = 0; i + 1 < n; ++i) {
      // evo: argmin over k > i of |(distances[k] − distances[i]) − Δ|. The lengths from i are
      // non-decreasing in k (also as rounded), so the minimum is at the last length below Δ or
      // the first one at or above it; on a tie numpy takes the first index, i.e. the start of a
      // run of equal lengths (standstill).
      const auto length = [&](std::size_t k) { return distances[k] - distances[i]; };
      std::size_t lo = i + 1, hi = n;  // first k with length(k) >= Δ, in [i+1, n]
      while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        if (length(mid) < delta) lo = mid + 1; else hi = mid;
      }
      std::size_t best = n;
      double best_residual = 0.0;
      if (lo > i + 1) {
        // First index of the run of lengths equal to length(lo − 1).
        const double below = length(lo - 1);
        std::size_t a = i + 1, b = lo - 1;
        while (a < b) {
          const std::size_t mid = a + (b - a) / 2;
          if (length(mid) < below) a = mid + 1; else b = mid;
        }
        best = a;
        best_residual = std::abs(length(a) - delta);
      }
      if (lo < n) {
        const double residual = std::abs(length(lo) - delta);
        if (best == n || residual < best_residual) {
          best = lo;
          best_residual = residual;
        }
      }
      if (best != n && !(best_residual > tol)) pairs.emplace_back(i, best);
    }
  } else {
    std::vector<std::size_t> ids;
    double current_path = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (i > 0) current_path += (position(i) - position(i - 1)).norm();
      if (current_path >= delta) {
        ids.push_back(i);
        current_path = 0.0;
      }
    }
    for (std::size_t k = 1; k < ids.size(); ++k) pairs.emplace_back(ids[k - 1], ids[k]);
  }
  return pairs;
}

IdPairs rpePairs(const PoseMatrices& estimate, const RpeOptions& options) {
  if (!(options.delta > 0.0) || !std::isfinite(options.delta)) {
    throw InputError("the RPE delta must be a positive number, not " +
                     formatDelta(options.delta));
  }
  IdPairs pairs;
  if (options.unit == DeltaUnit::kFrames) {
    if (options.delta != std::floor(options.delta)) {
      throw InputError("the RPE delta must be an integer for unit frames, not " +
                       formatDelta(options.delta));
    }
    pairs = pairsByIndex(estimate.size(), static_cast<std::size_t>(options.delta),
                         options.all_pairs);
  } else {
    pairs = pairsByPath(estimate, options.delta, options.delta * options.rel_delta_tol,
                        options.all_pairs);
  }
  if (pairs.empty()) {
    throw InputError("RPE delta = " + formatDelta(options.delta) + " (" +
                     deltaUnitName(options.unit) + ") produced no pose pairs among " +
                     std::to_string(estimate.size()) +
                     " matched poses - try a lower value or a less strict tolerance");
  }
  return pairs;
}

RpeResult computeRpe(const PoseMatrices& estimate, const PoseMatrices& groundtruth,
                     const RpeOptions& options) {
  if (estimate.size() != groundtruth.size()) {
    throw InputError("RPE needs associated trajectories of the same length (" +
                     std::to_string(estimate.size()) + " vs " +
                     std::to_string(groundtruth.size()) + " poses)");
  }
  RpeResult result;
  result.pairs = rpePairs(estimate, options);
  result.errors.reserve(result.pairs.size());
  for (const auto& [i, j] : result.pairs) {
    const Eigen::Matrix4d Q_rel = relativePose(groundtruth[i], groundtruth[j]);
    const Eigen::Matrix4d P_rel = relativePose(estimate[i], estimate[j]);
    result.errors.push_back(poseError(relativePose(Q_rel, P_rel), options.relation));
  }
  return result;
}

RpeResult computeRpe(const Trajectory& estimate, const Trajectory& groundtruth,
                     const RpeOptions& options) {
  return computeRpe(toPoseMatrices(estimate), toPoseMatrices(groundtruth), options);
}

}  // namespace vilog::eval
