#include "speed_profile.h"

#include <cmath>
#include <sstream>

#include "vilog/errors.h"

namespace vilog::sim {

double SpeedProfile::at(double t) const {
  if (speeds_mps.empty()) return 0.0;
  const double period = dt_s * static_cast<double>(speeds_mps.size());
  double u = std::fmod(std::max(t, 0.0), period) / dt_s;
  const size_t i = static_cast<size_t>(std::floor(u));
  const double f = u - static_cast<double>(i);
  const double a = speeds_mps[i % speeds_mps.size()];
  const double b = speeds_mps[(i + 1) % speeds_mps.size()];
  return a + f * (b - a);
}

SpeedProfile parseSpeedProfile(const std::string& text, const std::string& origin) {
  SpeedProfile profile;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  std::vector<double> times;
  while (std::getline(in, line)) {
    ++line_no;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream fields(line);
    double t, v;
    if (!(fields >> t)) continue;  // blank line
    if (!(fields >> v) || !std::isfinite(t) || !std::isfinite(v)) {
      throw InputError(origin + ":" + std::to_string(line_no) + ": expected 't_s speed_mps'");
    }
    times.push_back(t);
    profile.speeds_mps.push_back(v);
  }
  if (times.size() < 2) throw InputError(origin + ": a speed profile needs at least two rows");
  profile.dt_s = (times.back() - times.front()) / static_cast<double>(times.size() - 1);
  for (size_t i = 1; i < times.size(); ++i) {
    if (std::fabs(times[i] - times[i - 1] - profile.dt_s) > 0.01 * profile.dt_s + 1e-6) {
      throw InputError(origin + ": row " + std::to_string(i + 1) + ": rows are not uniformly spaced in time");
    }
  }
  return profile;
}

}  // namespace vilog::sim
