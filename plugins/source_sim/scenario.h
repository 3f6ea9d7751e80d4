#pragma once
#include <string>

#include "corridor.h"
#include "trajectory.h"
#include "world.h"

namespace vilog::sim {

/// The heading of the urban and mav scenarios at their start, from east towards north (deg):
/// not 0, which a static initialiser might assume.
inline constexpr double kDefaultStartHeadingDeg = 37.0;

/// A generated scenario: the true motion of the body and the static scene around it. Times are
/// seconds since the start of the scenario (true time); duration_s is how long data is generated.
struct Scenario {
  std::string name;
  Trajectory trajectory;
  World world;
  double duration_s = 0.0;
  /// Path length of the trajectory over the duration, m (for reports).
  double length_m = 0.0;
  /// The urban scenario's degenerate corridor, when asked for (present = false otherwise).
  Corridor corridor;
};

}  // namespace vilog::sim
