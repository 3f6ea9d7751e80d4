#include "heading_alignment.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace vilog::gnss {
namespace {

struct Fit {
  double yaw = 0.0;
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

// The closed-form fit over the pairs selected by `idx`; false when degenerate.
bool fitYaw(const std::vector<AlignmentPair>& pairs, const std::vector<std::size_t>& idx,
            Fit& fit) {
  Eigen::Vector3d mean_old = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_enu = Eigen::Vector3d::Zero();
  for (std::size_t i : idx) {
    mean_old += pairs[i].p_old;
    mean_enu += pairs[i].p_enu;
  }
  const double n = static_cast<double>(idx.size());
  mean_old /= n;
  mean_enu /= n;
  double dot = 0.0, cross = 0.0, norm = 0.0;
  for (std::size_t i : idx) {
    const Eigen::Vector2d a = (pairs[i].p_old - mean_old).head<2>();
    const Eigen::Vector2d b = (pairs[i].p_enu - mean_enu).head<2>();
    dot += a.dot(b);
    cross += a.x() * b.y() - a.y() * b.x();
    norm += a.norm() * b.norm();
  }
  // Degenerate: all points on top of each other (no horizontal motion).
  if (!(norm > 1e-9) || !std::isfinite(dot) || !std::isfinite(cross)) return false;
  fit.yaw = std::atan2(cross, dot);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(fit.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  fit.t = mean_enu - R * mean_old;  // z: mean height difference (R keeps z)
  return true;
}

}  // namespace

double horizontalSpan(const std::vector<AlignmentPair>& pairs) {
  double span = 0.0;
  for (const AlignmentPair& pair : pairs) {
    span = std::max(span, (pair.p_enu - pairs.front().p_enu).head<2>().norm());
  }
  return span;
}

std::optional<AlignmentResult> alignHeading(const std::vector<AlignmentPair>& pairs,
                                            const AlignmentOptions& options) {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (pairs[i].p_old.allFinite() && pairs[i].p_enu.allFinite()) idx.push_back(i);
  }
  AlignmentResult result;
  const std::size_t min_pairs = std::max<std::size_t>(options.min_pairs, 2);
  while (idx.size() >= min_pairs) {
    std::vector<AlignmentPair> kept;
    for (std::size_t i : idx) kept.push_back(pairs[i]);
    if (horizontalSpan(kept) < options.min_span_m) return std::nullopt;
    Fit fit;
    if (!fitYaw(pairs, idx, fit)) return std::nullopt;
    const Eigen::Quaterniond q(Eigen::AngleAxisd(fit.yaw, Eigen::Vector3d::UnitZ()));
    double sum_sq = 0.0, worst = -1.0;
    std::size_t worst_at = 0;
    std::vector<double> residuals;
    for (std::size_t k = 0; k < idx.size(); ++k) {
      const double r = (q * pairs[idx[k]].p_old + fit.t - pairs[idx[k]].p_enu).norm();
      residuals.push_back(r);
      sum_sq += r * r;
      if (r > worst) {
        worst = r;
        worst_at = k;
      }
    }
    const double rms = std::sqrt(sum_sq / static_cast<double>(idx.size()));
    std::nth_element(residuals.begin(), residuals.begin() + residuals.size() / 2, residuals.end());
    const double median = residuals[residuals.size() / 2];
    const bool outlier = worst > options.outlier_factor * median && worst > options.outlier_floor_m;
    if (rms <= options.max_rms_m && !outlier) {
      result.T_enu_old = Pose(fit.t, q);
      result.yaw_rad = fit.yaw;
      result.rms_m = rms;
      result.used = idx;
      std::sort(result.rejected.begin(), result.rejected.end());
      return result;
    }
    result.rejected.push_back(idx[worst_at]);
    idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(worst_at));
  }
  return std::nullopt;
}

}  // namespace vilog::gnss
