#include "eval/umeyama.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "vilog/errors.h"

namespace vilog::eval {

Eigen::Matrix4d Sim3Transform::matrix() const {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.topLeftCorner<3, 3>() = s * R;
  M.topRightCorner<3, 1>() = t;
  return M;
}

Pose Sim3Transform::apply(const Pose& T) const {
  Pose out;
  out.p = R * (s * T.p) + t;
  out.q = (Eigen::Quaterniond(R) * T.q).normalized();
  return out;
}

Eigen::Matrix4d Sim3Transform::apply(const Eigen::Matrix4d& T) const {
  Eigen::Matrix4d out = Eigen::Matrix4d::Identity();
  out.topLeftCorner<3, 3>() = R * T.topLeftCorner<3, 3>();
  out.topRightCorner<3, 1>() = R * (s * T.topRightCorner<3, 1>()) + t;
  return out;
}

Alignment parseAlignment(const std::string& name) {
  if (name == "none") return Alignment::kNone;
  if (name == "se3") return Alignment::kSe3;
  if (name == "sim3") return Alignment::kSim3;
  throw std::invalid_argument("unknown alignment '" + name + "' (expected se3, sim3 or none)");
}

std::string alignmentName(Alignment alignment) {
  switch (alignment) {
    case Alignment::kNone: return "none";
    case Alignment::kSe3: return "se3";
    case Alignment::kSim3: return "sim3";
  }
  return "?";
}

Sim3Transform umeyamaAlignment(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst,
                               bool with_scale) {
  if (src.cols() != dst.cols()) {
    throw InputError("Umeyama alignment needs as many source as destination points (" +
                     std::to_string(src.cols()) + " vs " + std::to_string(dst.cols()) + ")");
  }
  if (src.cols() == 0) throw InputError("Umeyama alignment needs at least one point pair");
  // evo refuses a cross-covariance with fewer than m - 1 = 2 singular values above machine
  // epsilon; Eigen::umeyama would return an arbitrary rotation instead.
  const double one_over_n = 1.0 / static_cast<double>(src.cols());
  const Eigen::Matrix3Xd src_demean = src.colwise() - src.rowwise().mean();
  const Eigen::Matrix3Xd dst_demean = dst.colwise() - dst.rowwise().mean();
  const Eigen::Matrix3d sigma = one_over_n * dst_demean * src_demean.transpose();
  const Eigen::Vector3d singular = Eigen::JacobiSVD<Eigen::Matrix3d>(sigma).singularValues();
  const int rank = static_cast<int>((singular.array() > std::numeric_limits<double>::epsilon())
                                        .count());
  if (rank < 2) {
    throw InputError("Umeyama alignment is not possible: degenerate covariance rank " +
                     std::to_string(rank) + " (the matched positions are identical or collinear)");
  }
  const Eigen::Matrix4d M = Eigen::umeyama(src, dst, with_scale);
  Sim3Transform T;
  T.s = with_scale ? std::cbrt(M.topLeftCorner<3, 3>().determinant()) : 1.0;
  T.R = M.topLeftCorner<3, 3>() / T.s;
  T.t = M.topRightCorner<3, 1>();
  return T;
}

namespace {

void checkSameLength(std::size_t estimate, std::size_t groundtruth) {
  if (estimate != groundtruth) {
    throw InputError("alignment needs associated trajectories of the same length (" +
                     std::to_string(estimate) + " vs " + std::to_string(groundtruth) + " poses)");
  }
}

}  // namespace

Sim3Transform alignTrajectory(Trajectory& estimate, const Trajectory& groundtruth,
                              Alignment alignment) {
  if (alignment == Alignment::kNone) return Sim3Transform{};
  checkSameLength(estimate.size(), groundtruth.size());
  Eigen::Matrix3Xd src(3, static_cast<Eigen::Index>(estimate.size()));
  Eigen::Matrix3Xd dst(3, static_cast<Eigen::Index>(groundtruth.size()));
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    src.col(static_cast<Eigen::Index>(i)) = estimate[i].T_w_b.p;
    dst.col(static_cast<Eigen::Index>(i)) = groundtruth[i].T_w_b.p;
  }
  const Sim3Transform T = umeyamaAlignment(src, dst, alignment == Alignment::kSim3);
  for (StampedPose& pose : estimate) pose.T_w_b = T.apply(pose.T_w_b);
  return T;
}

Sim3Transform alignPoses(PoseMatrices& estimate, const PoseMatrices& groundtruth,
                         Alignment alignment) {
  if (alignment == Alignment::kNone) return Sim3Transform{};
  checkSameLength(estimate.size(), groundtruth.size());
  Eigen::Matrix3Xd src(3, static_cast<Eigen::Index>(estimate.size()));
  Eigen::Matrix3Xd dst(3, static_cast<Eigen::Index>(groundtruth.size()));
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    src.col(static_cast<Eigen::Index>(i)) = estimate[i].topRightCorner<3, 1>();
    dst.col(static_cast<Eigen::Index>(i)) = groundtruth[i].topRightCorner<3, 1>();
  }
  const Sim3Transform T = umeyamaAlignment(src, dst, alignment == Alignment::kSim3);
  for (Eigen::Matrix4d& pose : estimate) pose = T.apply(pose);
  return T;
}

bool alignmentRotationIsWeak(double axis_sigma_deg, double are_deg) {
  return axis_sigma_deg > 0.1 && axis_sigma_deg > 0.25 * are_deg;
}

double alignmentAxisSigmaDeg(const PoseMatrices& aligned_estimate, const PoseMatrices& groundtruth) {
  checkSameLength(aligned_estimate.size(), groundtruth.size());
  const std::size_t n = groundtruth.size();
  if (n == 0) return std::numeric_limits<double>::infinity();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Matrix4d& T : groundtruth) mean += T.topRightCorner<3, 1>();
  mean /= static_cast<double>(n);
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  double squared_error = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d = groundtruth[i].topRightCorner<3, 1>() - mean;
    scatter += d * d.transpose();
    squared_error +=
        (aligned_estimate[i].topRightCorner<3, 1>() - groundtruth[i].topRightCorner<3, 1>()).squaredNorm();
  }
  // Σ r² about the principal line = the scatter's two smaller eigenvalues.
  const Eigen::Vector3d eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvalues();
  const double across = std::max(0.0, eigenvalues[0]) + std::max(0.0, eigenvalues[1]);
  const double e_rms = std::sqrt(squared_error / static_cast<double>(n));
  if (!(across > 0.0)) return std::numeric_limits<double>::infinity();
  return e_rms / std::sqrt(across) * 180.0 / M_PI;
}

}  // namespace vilog::eval
