#include "fault_log.h"

#include <charconv>
#include <filesystem>
#include <fstream>

#include "vilog/errors.h"

namespace vilog::sim {
namespace {

std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

}  // namespace

void writeFaultFiles(const std::string& directory, const std::string& sensor, const FaultLog& log, const World& world) {
  const std::filesystem::path dir(directory);
  {
    const auto path = dir / (sensor + "_faults.csv");
    std::ofstream out(path);
    if (!out) throw InputError(path.string() + ": cannot write");
    out << "# " << sensor << ": simulated faults, one row a fault; docs/dataset_format.md, \"Simulator fault lists\"\n";
    for (const auto& note : log.notes) out << "# " << note << "\n";
    out << "stamp_ns,kind,ids,value\n";
    std::string line;
    for (const auto& row : log.rows) {
      line = std::to_string(row.stamp);
      line += ',';
      line += row.kind;
      line += ',';
      for (size_t i = 0; i < row.ids.size(); ++i) {
        if (i) line += ' ';
        line += std::to_string(row.ids[i]);
      }
      line += ',';
      if (row.has_value) line += shortest(row.value);
      line += '\n';
      out << line;
    }
  }
  if (log.tracks.empty()) return;
  const auto path = dir / (sensor + "_tracks.csv");
  std::ofstream out(path);
  if (!out) throw InputError(path.string() + ": cannot write");
  out << "# " << sensor << ": the landmark each track follows (a wrong track's rows in " << sensor
      << "_faults.csv say which landmark it shows instead)\n";
  out << "track_id,landmark_id,x_m,y_m,z_m\n";
  for (const auto& t : log.tracks) {
    const Eigen::Vector3d& p = world.landmarks.at(t.landmark).p_w;
    out << t.track_id << ',' << t.landmark << ',' << shortest(p.x()) << ',' << shortest(p.y()) << ',' << shortest(p.z())
        << '\n';
  }
}

}  // namespace vilog::sim
