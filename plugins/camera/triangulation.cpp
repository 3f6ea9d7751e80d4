#include "triangulation.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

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

}  // namespace vilog::camera
