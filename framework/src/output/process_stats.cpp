#include "output/process_stats.h"

#include <fstream>
#include <sstream>
#include <string>

namespace vilog::kernel {

std::optional<double> parsePeakRssMegabytes(std::istream& status) {
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) != 0) continue;
    std::istringstream fields(line.substr(6));
    double kib = 0.0;
    std::string unit;
    if (!(fields >> kib >> unit) || unit != "kB" || kib < 0.0) return std::nullopt;
    return kib / 1024.0;
  }
  return std::nullopt;
}

std::optional<double> peakRssMegabytes() {
  std::ifstream status("/proc/self/status");
  if (!status) return std::nullopt;
  return parsePeakRssMegabytes(status);
}

}  // namespace vilog::kernel
