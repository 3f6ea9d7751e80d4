#include "world.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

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
  for (const auto& x : boxes) {
    if (x.yaw == 0.0) {
      grow(x.lo.x(), x.lo.y(), x.hi.x(), x.hi.y());
      continue;
    }
    const Eigen::Vector2d c = 0.5 * (x.lo + x.hi).head<2>(), h = 0.5 * (x.hi - x.lo).head<2>();
    const double ex = std::fabs(std::cos(x.yaw)) * h.x() + std::fabs(std::sin(x.yaw)) * h.y();
    const double ey = std::fabs(std::sin(x.yaw)) * h.x() + std::fabs(std::cos(x.yaw)) * h.y();
    grow(c.x() - ex, c.y() - ey, c.x() + ex, c.y() + ey);
  }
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

void World::rotateAbout(const Eigen::Vector2d& pivot, double angle) {
  const Eigen::Rotation2Dd R(angle);
  auto turn = [&](double& x, double& y) {
    const Eigen::Vector2d v = pivot + R * (Eigen::Vector2d(x, y) - pivot);
    x = v.x();
    y = v.y();
  };
  for (auto& b : boxes) {
    const Eigen::Vector2d c = 0.5 * (b.lo + b.hi).head<2>();
    Eigen::Vector2d c_new = c;
    turn(c_new.x(), c_new.y());
    b.lo.head<2>() += c_new - c;
    b.hi.head<2>() += c_new - c;
    b.yaw += angle;
  }
  for (auto& c : cylinders) turn(c.cx, c.cy);
  for (auto& s : spheres) turn(s.c.x(), s.c.y());
  for (auto& l : landmarks) turn(l.p_w.x(), l.p_w.y());
  finalize(cell_);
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
    // p in the box's own (unturned) frame.
    const Eigen::Vector3d c = 0.5 * (b.lo + b.hi);
    Eigen::Vector3d q = p;
    q.head<2>() = c.head<2>() + Eigen::Rotation2Dd(-b.yaw) * (p - c).head<2>();
    const Eigen::Vector3d out = (b.lo - q).cwiseMax(q - b.hi).cwiseMax(0.0);
    double d = out.norm();
    if (d == 0.0) {
      d = std::min({q.x() - b.lo.x(), b.hi.x() - q.x(), q.y() - b.lo.y(), b.hi.y() - q.y(),
                    q.z() - b.lo.z(), b.hi.z() - q.z()});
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
