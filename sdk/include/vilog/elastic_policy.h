#pragma once
#include <vector>

#include "vilog/export.h"
#include "vilog/ids.h"
#include "vilog/plugin.h"
#include "vilog/time.h"

namespace vilog {

/// What a policy sees of one factor after the first solve stage (Algorithm 1, line 5): never
/// Ceres, never the factor object.
///   d2         D = ‖e‖², the squared whitened residual, no robust loss.
///   dim        the residual dimension (χ² degrees of freedom).
///   stamp      the time of its keyframe (IMU clock).
struct FactorResidual {
  FactorId id = 0;
  Modality modality = 0;
  KeyframeId keyframe = kNoKeyframe;
  Timestamp stamp = 0;
  int dim = 0;
  double d2 = 0.0;
};

/// A modality declared degraded in a keyframe.
struct DegradedPair {
  Modality modality = 0;
  KeyframeId keyframe = kNoKeyframe;
  bool operator==(const DegradedPair& o) const {
    return modality == o.modality && keyframe == o.keyframe;
  }
};

/// A policy's verdict on one window: the factors to remove (sticky: they never come back) and
/// the (modality, keyframe) pairs declared degraded.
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

/// A culling policy. Input: the window's active factors with their D; output: what to remove
/// and what is degraded. Must be deterministic (same input, same output) and must never remove
/// an IMU or prior factor (the kernel refuses such a verdict and logs it).
class VILOG_API ElasticPolicy : public Plugin {
 public:
  ~ElasticPolicy() override;

  virtual PolicyDecision decide(const std::vector<FactorResidual>& factors,
                                const PolicyWindow& window) = 0;
};

}  // namespace vilog
