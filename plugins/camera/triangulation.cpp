#include "triangulation.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

namespace vilog::camera {

std::optional<Triangulated> triangulate(const std::vector<Ray>& rays, double min_depth_m) {
  if (rays.size() < 2) return std::nullopt;
  Eigen::MatrixXd A(2 * rays.size(), 4);
  for (std::size_t k = 0; k < rays.size(); ++k) {
    const Pose T_c_w = rays[k].T_w_c.inverse();
    Eigen::Matrix<double, 3, 4> P;
    P.leftCols<3>() = T_c_w.q.toRotationMatrix();
    P.col(3) = T_c_w.p;
    Eigen::RowVector4d r0 = rays[k].xy.x() * P.row(2) - P.row(0);
    Eigen::RowVector4d r1 = rays[k].xy.y() * P.row(2) - P.row(1);
    A.row(2 * k) = r0 / std::max(r0.norm(), 1e-12);
    A.row(2 * k + 1) = r1 / std::max(r1.norm(), 1e-12);
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d s = svd.singularValues();
  if (!(s(2) > 1e-9 * std::max(1.0, s(0)))) return std::nullopt;
  const Eigen::Vector4d h = svd.matrixV().col(3);
  if (!(std::fabs(h(3)) > 1e-12)) return std::nullopt;
  Triangulated out;
  out.p_w = h.head<3>() / h(3);
  if (!out.p_w.allFinite()) return std::nullopt;
  const Eigen::Vector3d first = rays.front().T_w_c.q * Eigen::Vector3d(rays.front().xy.x(), rays.front().xy.y(), 1.0);
  for (const Ray& ray : rays) {
    const Eigen::Vector3d p_c = ray.T_w_c.inverse() * out.p_w;
    if (!(p_c.z() > min_depth_m)) return std::nullopt;
    const Eigen::Vector3d d = ray.T_w_c.q * Eigen::Vector3d(ray.xy.x(), ray.xy.y(), 1.0);
    const double cosine = std::clamp(first.dot(d) / (first.norm() * d.norm()), -1.0, 1.0);
    out.parallax_rad = std::max(out.parallax_rad, std::acos(cosine));
  }
  return out;
}

namespace {

std::vector<Ray> selected(const std::vector<Ray>& rays, const std::vector<bool>& keep) {
  std::vector<Ray> out;
  for (std::size_t k = 0; k < rays.size(); ++k) {
    if (keep[k]) out.push_back(rays[k]);
  }
  return out;
}

// D_k of every kept ray against p_w (infinity for a ray that sees the point behind it).
std::vector<double> disagreements(const std::vector<Ray>& rays, const std::vector<Eigen::Matrix2d>& S,
                                  const std::vector<bool>& keep, const Eigen::Vector3d& p_w) {
  std::vector<double> d2(rays.size(), 0.0);
  for (std::size_t k = 0; k < rays.size(); ++k) {
    if (!keep[k]) continue;
    const Eigen::Vector3d p_c = rays[k].T_w_c.inverse() * p_w;
    if (!(p_c.z() > 0.0)) {
      d2[k] = std::numeric_limits<double>::infinity();
      continue;
    }
    const Eigen::Vector2d r = p_c.head<2>() / p_c.z() - rays[k].xy;
    d2[k] = 0.5 * (S[k] * r).squaredNorm();
  }
  return d2;
}

}  // namespace

std::optional<ConsistentTriangulation> triangulateConsistent(const std::vector<Ray>& rays,
                                                             const std::vector<Eigen::Matrix2d>& sqrt_information,
                                                             double min_depth_m, double gate_d2) {
  if (rays.size() < 2 || sqrt_information.size() != rays.size()) return std::nullopt;
  std::vector<bool> keep(rays.size(), true);
  std::size_t kept = rays.size();
  while (true) {
    std::optional<Triangulated> point = triangulate(selected(rays, keep), min_depth_m);
    if (!point) {
      if (kept <= 2) return std::nullopt;
      // Leave each kept ray out in turn; drop the one whose absence fits the rest best.
      double best = std::numeric_limits<double>::infinity();
      std::size_t drop = rays.size();
      for (std::size_t k = 0; k < rays.size(); ++k) {
        if (!keep[k]) continue;
        keep[k] = false;
        if (const std::optional<Triangulated> p = triangulate(selected(rays, keep), min_depth_m)) {
          const std::vector<double> d2 = disagreements(rays, sqrt_information, keep, p->p_w);
          const double worst = *std::max_element(d2.begin(), d2.end());
          if (worst < best) {
            best = worst;
            drop = k;
          }
        }
        keep[k] = true;
      }
      if (drop == rays.size()) return std::nullopt;
      keep[drop] = false;
      --kept;
      continue;
    }
    const std::vector<double> d2 = disagreements(rays, sqrt_information, keep, point->p_w);
    const auto worst = static_cast<std::size_t>(std::max_element(d2.begin(), d2.end()) - d2.begin());
    if (d2[worst] > gate_d2) {
      if (kept <= 2) return std::nullopt;
      keep[worst] = false;
      --kept;
      continue;
    }
    return ConsistentTriangulation{*point, keep};
  }
}

}  // namespace vilog::camera
