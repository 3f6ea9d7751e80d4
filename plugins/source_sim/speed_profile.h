#pragma once
#include <string>
#include <vector>

namespace vilog::sim {

/// A forward-speed profile sampled uniformly: speeds_mps[k] at t = k·dt_s.
struct SpeedProfile {
  double dt_s = 0.1;
  std::vector<double> speeds_mps;

  /// The speed at t (linear interpolation; the profile repeats after its end).
  double at(double t) const;
};

/// Parses "t_s speed_mps" lines ('#' comments), uniformly spaced; `origin` names the text in
/// errors. Throws InputError on a malformed line or a non-uniform time column.
SpeedProfile parseSpeedProfile(const std::string& text, const std::string& origin);

/// The built-in profile: configs/sim/street00_speed_10hz.txt (the real i2Nav-Robot street00
/// wheel-odometer speed, 10 Hz), compiled into the plugin so that no file is needed at run time.
const char* builtinSpeedProfileText();

}  // namespace vilog::sim
