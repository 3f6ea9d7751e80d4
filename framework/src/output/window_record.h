#pragma once
#include <map>
#include <string>
#include <vector>

#include "vilog/elastic_policy.h"
#include "vilog/ids.h"
#include "vilog/pose.h"
#include "vilog/sensor_plugin.h"
#include "vilog/time.h"

namespace vilog::kernel {

/// One keyframe's estimate as it is written out.
struct KeyframeEstimate {
  KeyframeId id = kNoKeyframe;
  Timestamp stamp = 0;
  Pose T_w_b;
};

/// What the graph manager records of one solved window (DESIGN.md, graph manager): the inputs
/// of topology.csv, timing.csv, calibration.csv and trajectory_realtime.tum.
///   topology          active modality letters in canonical order L, V, I, G, then others
///                     ("LVIG", "VI", "I"); a modality is active when one of its sensors has a
///                     surviving factor within that sensor's expected gap before the newest
///                     keyframe (GraphManager::topologyOfNewest).
///   factors_before / factors_after  per modality letter, in the window, before and after the
///                     policy's culling.
///   degraded          the frames (modality, keyframe, sensor) declared degraded in this window.
///   degenerate        the frames their sensor flagged degenerate in this window
///                     (GraphAccess::flagDegenerate: poorly constrained, not inconsistent).
///   failed            modalities whose plugin threw in this window.
///   backend_ms        the window's solve time (both stages, policy, marginalisation).
///   newest            the newest keyframe's estimate after the solve (the realtime output).
///   calibration       every sensor's report() after the solve.
///   calib_rank, calib_min_eigenvalue  local observability of the calibration states: rank and
///                     smallest eigenvalue of their Schur complement Λ_θ (eq. 18); rank -1 when
///                     no calibration state is estimated.
struct WindowRecord {
  std::int64_t index = 0;
  Timestamp oldest = 0;
  Timestamp newest_stamp = 0;
  std::string topology;
  std::map<Modality, int> factors_before;
  std::map<Modality, int> factors_after;
  std::vector<DegradedPair> degraded;
  std::vector<DegradedPair> degenerate;
  std::vector<Modality> failed;
  double backend_ms = 0.0;
  KeyframeEstimate newest;
  std::vector<ReportValue> calibration;
  int calib_rank = -1;
  double calib_min_eigenvalue = 0.0;
};

}  // namespace vilog::kernel
