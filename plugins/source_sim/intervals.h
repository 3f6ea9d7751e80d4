#pragma once
#include <utility>
#include <vector>

namespace vilog::sim {

/// A list of closed time intervals [t0, t1] in seconds since the start of the scenario (true
/// time): loss, outage and darkness windows.
struct Intervals {
  std::vector<std::pair<double, double>> spans;

  /// Whether t lies in one of the intervals.
  bool contains(double t) const {
    for (const auto& s : spans) {
      if (t >= s.first && t <= s.second) return true;
    }
    return false;
  }
};

}  // namespace vilog::sim
