#pragma once
#include <map>
#include <optional>
#include <utility>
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

/// One factor the policy removed in a window (a row of culling.csv): its id, owner, modality,
/// keyframe (and that keyframe's stamp), D = ‖e‖² and dimension when it was judged, whether it
/// went with its frame (the frame (sensor, keyframe) is degraded: the > 50 % rule) or alone,
/// and the blocks it touched with the stamp of each block's anchor keyframe (a reprojection
/// factor names its feature block `feat/<cam>/<track id>`, anchored at the feature's anchor
/// keyframe, and both keyframes' nav blocks; a test maps a row to the simulator's fault list
/// through them).
struct CulledFactor {
  FactorId id = 0;
  std::string sensor;
  Modality modality = 0;
  KeyframeId keyframe = kNoKeyframe;
  Timestamp stamp = 0;
  double d2 = 0.0;
  int dim = 0;
  bool frame_degraded = false;
  /// The factor's blocks, each with its anchor keyframe's stamp (nullopt: anchored at no
  /// keyframe, or that keyframe is not in the window).
  std::vector<std::pair<std::string, std::optional<Timestamp>>> blocks;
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
///   culled            every factor the policy removed in this window (CulledFactor).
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
  std::vector<CulledFactor> culled;
  std::vector<DegradedPair> degenerate;
  std::vector<Modality> failed;
  double backend_ms = 0.0;
  KeyframeEstimate newest;
  std::vector<ReportValue> calibration;
  int calib_rank = -1;
  double calib_min_eigenvalue = 0.0;
};

}  // namespace vilog::kernel
