#include "truth_trajectory.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "vilog/so3.h"

namespace vilog::conformance {
namespace {

constexpr std::size_t kStencil = 5;

// The k-th divided difference of positions over samples [first, first + k] (seconds from `t`).
Eigen::Vector3d dividedDifference(const std::vector<GroundTruthPose>& samples, std::size_t first,
                                  std::size_t k, Timestamp t) {
  Eigen::Vector3d d[kStencil];
  double tau[kStencil];
  for (std::size_t i = 0; i <= k; ++i) {
    d[i] = samples[first + i].T_w_b.p;
    tau[i] = toSeconds(samples[first + i].stamp - t);
  }
  for (std::size_t level = 1; level <= k; ++level) {
    for (std::size_t i = 0; i + level <= k; ++i) {
      d[i] = (d[i + 1] - d[i]) / (tau[i + level] - tau[i]);
    }
  }
  return d[0];
}

}  // namespace

TruthTrajectory::TruthTrajectory(std::vector<GroundTruthPose> samples) {
  samples_.reserve(samples.size());
  for (GroundTruthPose& s : samples) {
    if (!samples_.empty() && s.stamp <= samples_.back().stamp) continue;
    samples_.push_back(std::move(s));
  }
}

std::optional<NavTruth> TruthTrajectory::at(Timestamp t) const {
  const std::size_t n = samples_.size();
  if (n < 2 || t < samples_.front().stamp || t > samples_.back().stamp) return std::nullopt;
  // The sample nearest t.
  const auto upper =
      std::lower_bound(samples_.begin(), samples_.end(), t,
                       [](const GroundTruthPose& g, Timestamp s) { return g.stamp < s; });
  std::size_t nearest = static_cast<std::size_t>(upper - samples_.begin());
  if (nearest == n) {
    nearest = n - 1;
  } else if (nearest > 0 && t - samples_[nearest - 1].stamp < samples_[nearest].stamp - t) {
    nearest -= 1;
  }
  // The stencil: of the windows of `count` consecutive samples that contain t, the one whose
  // highest divided difference is smallest (ENO): a simulator's truth is a spline, a polynomial
  // between its knots, and a window inside one piece interpolates it exactly, while one that
  // straddles a knot (a jump in the jerk) does not. Ties go to the most centred window.
  const std::size_t count = std::min(kStencil, n);
  std::size_t first = nearest >= count / 2 ? nearest - count / 2 : 0;
  first = std::min(first, n - count);
  if (count == kStencil) {
    const std::size_t centred = first;
    double best = HUGE_VAL;
    const std::size_t lo = nearest >= count - 1 ? nearest - (count - 1) : 0;
    const std::size_t hi = std::min(nearest, n - count);
    // Centred first, then outwards, so that a tie keeps the more centred window.
    for (std::size_t offset = 0; offset < count; ++offset) {
      for (int side : {-1, 1}) {
        if (offset == 0 && side == 1) continue;
        const long candidate = static_cast<long>(centred) + side * static_cast<long>(offset);
        if (candidate < static_cast<long>(lo) || candidate > static_cast<long>(hi)) continue;
        const std::size_t c = static_cast<std::size_t>(candidate);
        if (samples_[c].stamp > t || samples_[c + count - 1].stamp < t) continue;
        const double indicator = dividedDifference(samples_, c, count - 1, t).norm();
        if (indicator < best * (1.0 - 1e-6)) {
          best = indicator;
          first = c;
        }
      }
    }
  }

  // Times in seconds relative to t (small numbers: no loss of the int64 nanoseconds).
  const GroundTruthPose& middle = samples_[first + count / 2];
  const Eigen::Quaterniond q_c = middle.T_w_b.q.normalized();
  double tau[kStencil];
  Eigen::Vector3d p[kStencil];
  Eigen::Vector3d phi[kStencil];
  for (std::size_t i = 0; i < count; ++i) {
    const GroundTruthPose& g = samples_[first + i];
    tau[i] = toSeconds(g.stamp - t);
    p[i] = g.T_w_b.p;
    Eigen::Quaterniond dq = g.T_w_b.q.normalized() * q_c.conjugate();
    if (dq.w() < 0.0) dq.coeffs() = -dq.coeffs();
    phi[i] = so3::log(dq);
  }
  // Lagrange basis at τ = 0 (t itself) and its derivative.
  double L[kStencil];
  double dL[kStencil];
  for (std::size_t i = 0; i < count; ++i) {
    double value = 1.0;
    for (std::size_t j = 0; j < count; ++j) {
      if (j != i) value *= (0.0 - tau[j]) / (tau[i] - tau[j]);
    }
    L[i] = value;
    double slope = 0.0;
    for (std::size_t k = 0; k < count; ++k) {
      if (k == i) continue;
      double term = 1.0 / (tau[i] - tau[k]);
      for (std::size_t j = 0; j < count; ++j) {
        if (j != i && j != k) term *= (0.0 - tau[j]) / (tau[i] - tau[j]);
      }
      slope += term;
    }
    dL[i] = slope;
  }
  NavTruth truth;
  const GroundTruthPose& at_nearest = samples_[nearest];
  if (at_nearest.stamp == t) {
    // On a sample: its pose as it is (only the velocity needs the neighbours).
    truth.T_w_b = Pose(at_nearest.T_w_b.p, at_nearest.T_w_b.q.normalized());
  } else {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Vector3d rotation = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < count; ++i) {
      position += L[i] * p[i];
      rotation += L[i] * phi[i];
    }
    truth.T_w_b = Pose(position, (so3::exp(rotation) * q_c).normalized());
  }
  for (std::size_t i = 0; i < count; ++i) truth.v_w += dL[i] * p[i];
  return truth;
}

}  // namespace vilog::conformance
