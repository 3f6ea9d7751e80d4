#pragma once
#include <string>

#include "vilog/factor.h"

namespace vilog::camera {

/// The random walk linking two consecutive per-keyframe camera offsets (calib/<cam>/dt/<a>,
/// calib/<cam>/dt/<b>, a before b):
///   e = (δt_b − δt_a) / (σ_rw √(t_b − t_a))      σ_rw in s/√s
/// Modality P (never culled), on no keyframe: it touches no navigation block, so it never
/// blocks a world-frame change, and it leaves the window with the older offset's keyframe,
/// marginalised with that offset (not dropped).
class OffsetRandomWalk final : public Factor {
 public:
  /// σ_rw > 0 and interval_s > 0 (throws std::invalid_argument naming the blocks).
  OffsetRandomWalk(const std::string& older, const std::string& newer, double sigma_s_per_sqrt_s,
                   double interval_s);

  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override;

  double inverseSigma() const { return inverse_sigma_; }

 private:
  double inverse_sigma_;
};

}  // namespace vilog::camera
