#pragma once
#include <string>

#include "output/output_file.h"
#include "output/window_record.h"

namespace vilog::kernel {

/// culling.csv: one row per factor the policy removed (WindowRecord::culled), in window order,
///   window,factor,sensor,modality,keyframe,keyframe_stamp,d2,dim,frame_degraded,blocks
/// `factor` is the kernel's factor id, `keyframe` and `keyframe_stamp` (s, nine decimals; empty
/// for a factor without a keyframe) its keyframe, `d2` the D = ‖e‖² it was judged on and `dim`
/// its residual dimension, `frame_degraded` 1 when it went with its degraded frame (the > 50 %
/// rule; the frame is listed in topology.csv's `degraded` of this or an earlier window) and 0
/// when it was rejected on its own; `blocks` the state blocks it touched, space-separated, a
/// block anchored at a keyframe of the window followed by '@' and that keyframe's stamp
/// (`nav/12/pose@1700000031.200000000`; a reprojection factor's `feat/<cam>/<track id>@<stamp>`
/// names its track and its anchor keyframe). A run that culls nothing writes the header only.
class CullingTable {
 public:
  /// Opens (truncates) the file and writes the header; throws vilog::InputError when it cannot.
  explicit CullingTable(const std::string& path);

  /// Queues the window's rows.
  void add(const WindowRecord& record);
  /// Writes what is queued.
  void flush() { file_.flush(); }
  void close() { file_.close(); }

 private:
  OutputFile file_;
};

}  // namespace vilog::kernel
