#pragma once
#include <string>
#include <utility>
#include <vector>

#include "vilog/export.h"
#include "vilog/ids.h"
#include "vilog/plugin.h"
#include "vilog/time.h"

namespace vilog {

/// What a policy sees of one factor after the first solve stage (Algorithm 1, line 5): never
/// Ceres, never the factor object.
///   sensor     the sensor instance that added it (`sensors.<name>`; "kernel" for the
///              marginalisation prior). A frame is one sensor's factors on one keyframe: two
///              cameras are two frames of one modality letter on a keyframe.
///   keyframe   the keyframe it belongs to (its frame); stamp that keyframe's time (IMU clock).
///   dim        the residual dimension (χ² degrees of freedom).
///   d2         D = ‖e‖², the squared whitened residual, no robust loss.
///   frame_all      N^all of its frame: every factor the frame has had, those culled in earlier
///                  windows included (the factors a plugin retired and replaced are not counted
///                  twice: N^all is the frame's active factors plus its culled ones).
///   frame_removed  how many of them were culled in earlier windows (sticky: they are not in the
///                  input any more). The kernel keeps both, so that policies stay stateless.
struct FactorResidual {
  FactorId id = 0;
  Modality modality = 0;
  KeyframeId keyframe = kNoKeyframe;
  Timestamp stamp = 0;
  int dim = 0;
  double d2 = 0.0;
  std::string sensor;
  int frame_all = 0;
  int frame_removed = 0;
};

/// A frame declared degraded: one sensor's factors of one modality on one keyframe. A degraded
/// frame stays degraded: the kernel refuses that sensor's later factors on that keyframe. A pair
/// without a sensor ("") stands for every sensor of that modality with factors on the keyframe.
struct DegradedPair {
  DegradedPair() = default;
  DegradedPair(Modality m, KeyframeId kf, std::string sensor_name = std::string())
      : modality(m), keyframe(kf), sensor(std::move(sensor_name)) {}

  Modality modality = 0;
  KeyframeId keyframe = kNoKeyframe;
  std::string sensor;
  bool operator==(const DegradedPair& o) const {
    return modality == o.modality && sensor == o.sensor && keyframe == o.keyframe;
  }
  bool operator<(const DegradedPair& o) const {
    if (modality != o.modality) return modality < o.modality;
    if (keyframe != o.keyframe) return keyframe < o.keyframe;
    return sensor < o.sensor;
  }
};

/// A policy's verdict on one window: the factors to remove (sticky: they never come back) and
/// the frames declared degraded.
struct PolicyDecision {
  std::vector<FactorId> remove;
  std::vector<DegradedPair> degraded;
};

/// The window the policy judges.
struct PolicyWindow {
  std::int64_t index = 0;
  Timestamp oldest = 0;
  Timestamp newest = 0;
};

/// A culling policy. Input: the window's active factors with their D and their frame's tallies;
/// output: what to remove and what is degraded. Must be deterministic (same input, same output) and must never remove
/// an IMU or prior factor (the kernel refuses such a verdict and logs it).
class VILOG_API ElasticPolicy : public Plugin {
 public:
  ~ElasticPolicy() override;

  virtual PolicyDecision decide(const std::vector<FactorResidual>& factors,
                                const PolicyWindow& window) = 0;
};

}  // namespace vilog
