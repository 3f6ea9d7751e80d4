#include "offset_random_walk.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "vilog/ids.h"

namespace vilog::camera {
namespace {

double checkedInverseSigma(const std::string& older, const std::string& newer, double sigma,
                    double interval_s) {
  if (!(sigma > 0.0) || !std::isfinite(sigma) || !(interval_s > 0.0) || !std::isfinite(interval_s)) {
    throw std::invalid_argument("offset random walk '" + older + "' -> '" + newer +
                                "': sigma and interval must be > 0 and finite");
  }
  return 1.0 / (sigma * std::sqrt(interval_s));
}

}  // namespace

OffsetRandomWalk::OffsetRandomWalk(const std::string& older, const std::string& newer,
                                   double sigma_s_per_sqrt_s, double interval_s)
    : Factor(modality::kPrior, kNoKeyframe, 1, std::vector<std::string>{older, newer}),
      inverse_sigma_(checkedInverseSigma(older, newer, sigma_s_per_sqrt_s, interval_s)) {
  if (older == newer) throw std::invalid_argument("offset random walk on one block '" + older + "'");
}

bool OffsetRandomWalk::evaluate(const double* const* parameters, double* residuals,
                                double** jacobians) const {
  residuals[0] = inverse_sigma_ * (parameters[1][0] - parameters[0][0]);
  if (!std::isfinite(residuals[0])) return false;
  if (jacobians != nullptr) {
    if (jacobians[0] != nullptr) jacobians[0][0] = -inverse_sigma_;
    if (jacobians[1] != nullptr) jacobians[1][0] = inverse_sigma_;
  }
  return true;
}

}  // namespace vilog::camera
