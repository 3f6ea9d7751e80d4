#pragma once
#include <Eigen/Core>
#include <string>

#include "vilog/factor.h"

namespace vilog::gnss {

/// A prior on the estimated antenna lever arm p_b_antenna (a Euclidean 3-vector block): keeps it
/// near its configured value while the motion does not make it observable (straight driving),
///   e = (p_b_antenna − p_b_antenna_prior) / σ.
/// Modality P (never culled); it belongs to no keyframe and stays for the run (the block is a
/// calibration block, never marginalised), so its information is counted once.
class LeverArmPrior final : public Factor {
 public:
  LeverArmPrior(const std::string& block, const Eigen::Vector3d& prior, double sigma_m);

  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector3d prior_;
  double inverse_sigma_;
};

}  // namespace vilog::gnss
