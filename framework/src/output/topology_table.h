#pragma once
#include <string>
#include <vector>

#include "output/output_file.h"
#include "output/window_record.h"

namespace vilog::kernel {

/// topology.csv: one row per window,
///   window,newest_stamp,topology,L_before,L_after,V_before,V_after,I_before,I_after,
///   G_before,G_after,P_before,P_after,[X_before,X_after ...],other_factors,degraded,failed,
///   degenerate
/// The factor counts per modality in the window before and after the policy's culling: always
/// the columns of L, V, I, G and P (the prior), in the canonical order of topology strings, then
/// the plugin-defined letters present in the first window's counts (in letter order); a count
/// that is absent is 0. A letter first seen in a later window cannot get a column in a streamed
/// file: it goes into `other_factors` as "X:before/after" items joined with ';'. `degraded` is
/// the frames declared degraded in that window as "M:sensor@kf" (modality letter, sensor
/// instance, keyframe number; e.g. "V:cam0@12") joined with ';', in (modality, keyframe, sensor)
/// order; `failed` the letters of the modalities whose plugin threw, joined with ';';
/// `degenerate` the frames their sensor flagged degenerate in that window (poorly constrained,
/// not culled: GraphAccess::flagDegenerate), written as `degraded` is.
class TopologyTable {
 public:
  /// Opens (truncates) the file; throws vilog::InputError when it cannot.
  explicit TopologyTable(const std::string& path);

  /// Queues the window's row (and the header, with the first window).
  void add(const WindowRecord& record);
  /// Writes what is queued.
  void flush() { file_.flush(); }
  /// Writes the header if no window came, flushes and closes.
  void close();

 private:
  void writeHeader();

  OutputFile file_;
  bool header_written_ = false;
  std::vector<Modality> columns_;
};

}  // namespace vilog::kernel
