#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "vilog/time.h"
#include "world.h"

namespace vilog::sim {

/// One listed fault: a row of `<sensor>_faults.csv` (docs/dataset_format.md, "Simulator fault
/// lists"). `stamp` is the measurement's stamp (sensor clock) — for a measurement that was not
/// emitted (loss, outage), the stamp it would have had. `ids` are feature ids (camera) or point
/// indices into the cloud (LiDAR), ascending; `value` is the kind's one number (documented per
/// kind), absent when `has_value` is false.
struct FaultRow {
  Timestamp stamp = 0;
  std::string kind;
  std::vector<std::uint64_t> ids;
  double value = 0.0;
  bool has_value = false;
};

/// A camera track's birth: its id and the landmark (index into World::landmarks) it follows.
struct TrackBirth {
  std::uint64_t track_id = 0;
  std::uint32_t landmark = 0;
};

/// What a simulated stream lists beside the data: its faults in stamp order and, for a camera,
/// every track's landmark. The estimator never reads it.
struct FaultLog {
  std::vector<FaultRow> rows;
  std::vector<TrackBirth> tracks;
  /// Free comment lines written at the top of the file (without the leading "# ").
  std::vector<std::string> notes;

  void add(Timestamp stamp, const char* kind) { rows.push_back(FaultRow{stamp, kind, {}, 0.0, false}); }
  void add(Timestamp stamp, const char* kind, std::vector<std::uint64_t> ids) {
    rows.push_back(FaultRow{stamp, kind, std::move(ids), 0.0, false});
  }
  void add(Timestamp stamp, const char* kind, std::vector<std::uint64_t> ids, double value) {
    rows.push_back(FaultRow{stamp, kind, std::move(ids), value, true});
  }
};

/// Writes `<directory>/<sensor>_faults.csv` (header `stamp_ns,kind,ids,value`) and, when the
/// log has tracks, `<directory>/<sensor>_tracks.csv` (`track_id,landmark_id,x_m,y_m,z_m`, the
/// landmark's position in `world`). Numbers in shortest round-trip form.
void writeFaultFiles(const std::string& directory, const std::string& sensor, const FaultLog& log, const World& world);

}  // namespace vilog::sim
