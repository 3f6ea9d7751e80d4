#include "world.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vilog::sim {

Eigen::Vector4d World::boundsXY() const {
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector4d b(inf, inf, -inf, -inf);
  auto grow = [&b](double x0, double y0, double x1, double y1) {
    b[0] = std::min(b[0], x0);
    b[1] = std::min(b[1], y0);
    b[2] = std::max(b[2], x1);
    b[3] = std::max(b[3], y1);
  };
  for (const auto& x : boxes) grow(x.lo.x(), x.lo.y(), x.hi.x(), x.hi.y());
  for (const auto& c : cylinders) grow(c.cx - c.r, c.cy - c.r, c.cx + c.r, c.cy + c.r);
  for (const auto& s : spheres) grow(s.c.x() - s.r, s.c.y() - s.r, s.c.x() + s.r, s.c.y() + s.r);
  for (const auto& l : landmarks) grow(l.p_w.x(), l.p_w.y(), l.p_w.x(), l.p_w.y());
  if (b[0] > b[2]) b = Eigen::Vector4d(-1, -1, 1, 1);
  return b;
}

double World::topZ() const {
  double z = ground_z;
  for (const auto& x : boxes) z = std::max(z, x.hi.z());
  for (const auto& c : cylinders) z = std::max(z, c.z1);
  for (const auto& s : spheres) z = std::max(z, s.c.z() + s.r);
  return z;
}

void World::finalize(double cell_size) {
  cell_ = cell_size;
  const Eigen::Vector4d b = boundsXY();
  grid_lo_ = Eigen::Vector2d(b[0] - 1.0, b[1] - 1.0);
  nx_ = std::max(1, static_cast<int>(std::ceil((b[2] + 1.0 - grid_lo_.x()) / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((b[3] + 1.0 - grid_lo_.y()) / cell_)));
  std::vector<std::uint32_t> count(static_cast<size_t>(nx_) * ny_ + 1, 0);
  auto cellOf = [this](const Eigen::Vector3d& p) {
    const int ix = std::clamp(static_cast<int>((p.x() - grid_lo_.x()) / cell_), 0, nx_ - 1);
    const int iy = std::clamp(static_cast<int>((p.y() - grid_lo_.y()) / cell_), 0, ny_ - 1);
    return static_cast<size_t>(iy) * nx_ + ix;
  };
  for (const auto& l : landmarks) ++count[cellOf(l.p_w) + 1];
  for (size_t i = 1; i < count.size(); ++i) count[i] += count[i - 1];
  cell_start_ = count;
  cell_items_.assign(landmarks.size(), 0);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::uint32_t i = 0; i < landmarks.size(); ++i) cell_items_[fill[cellOf(landmarks[i].p_w)]++] = i;
}

void World::landmarksNear(const Eigen::Vector3d& centre, double radius,
                          std::vector<std::uint32_t>& out) const {
  out.clear();
  if (nx_ == 0) return;
  const int x0 = std::max(0, static_cast<int>(std::floor((centre.x() - radius - grid_lo_.x()) / cell_)));
  const int x1 = std::min(nx_ - 1, static_cast<int>(std::floor((centre.x() + radius - grid_lo_.x()) / cell_)));
  const int y0 = std::max(0, static_cast<int>(std::floor((centre.y() - radius - grid_lo_.y()) / cell_)));
  const int y1 = std::min(ny_ - 1, static_cast<int>(std::floor((centre.y() + radius - grid_lo_.y()) / cell_)));
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      const size_t c = static_cast<size_t>(iy) * nx_ + ix;
      out.insert(out.end(), cell_items_.begin() + cell_start_[c], cell_items_.begin() + cell_start_[c + 1]);
    }
  }
}

double World::distanceToSurface(const Eigen::Vector3d& p) const {
  double best = std::fabs(p.z() - ground_z);
  for (const auto& b : boxes) {
    const Eigen::Vector3d out = (b.lo - p).cwiseMax(p - b.hi).cwiseMax(0.0);
    double d = out.norm();
    if (d == 0.0) {
      d = std::min({p.x() - b.lo.x(), b.hi.x() - p.x(), p.y() - b.lo.y(), b.hi.y() - p.y(),
                    p.z() - b.lo.z(), b.hi.z() - p.z()});
    }
    best = std::min(best, d);
  }
  for (const auto& c : cylinders) {
    const double dr = std::hypot(p.x() - c.cx, p.y() - c.cy) - c.r;
    const double dz = std::max({c.z0 - p.z(), p.z() - c.z1, 0.0});
    double d;
    if (dr <= 0 && dz == 0) {
      d = std::min({-dr, p.z() - c.z0, c.z1 - p.z()});
    } else {
      d = std::hypot(std::max(dr, 0.0), dz);
    }
    best = std::min(best, d);
  }
  for (const auto& s : spheres) best = std::min(best, std::fabs((p - s.c).norm() - s.r));
  return best;
}

}  // namespace vilog::sim
