#include "ray_caster.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace vilog::sim {
namespace {

constexpr std::uint32_t kTypeBox = 0, kTypeCylinder = 1, kTypeSphere = 2;
constexpr double kEps = 1e-9;

inline std::uint32_t encode(std::uint32_t type, std::uint32_t index) { return (type << 30) | index; }

// Slab test; returns the entry distance (> kEps) and the entry face normal.
inline bool hitBox(const Box& b, const Eigen::Vector3d& o, const Eigen::Vector3d& inv_d, double t_max,
                   double& t, Eigen::Vector3d& n) {
  double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
  int axis = -1;
  for (int k = 0; k < 3; ++k) {
    double a = (b.lo[k] - o[k]) * inv_d[k];
    double c = (b.hi[k] - o[k]) * inv_d[k];
    if (std::isnan(a) || std::isnan(c)) {  // ray parallel to the slab and on its plane
      if (o[k] < b.lo[k] || o[k] > b.hi[k]) return false;
      continue;
    }
    if (a > c) std::swap(a, c);
    if (a > t0) {
      t0 = a;
      axis = k;
    }
    t1 = std::min(t1, c);
  }
  if (t0 > t1 || t0 <= kEps || t0 > t_max || axis < 0) return false;
  t = t0;
  n = Eigen::Vector3d::Zero();
  n[axis] = inv_d[axis] > 0 ? -1.0 : 1.0;
  return true;
}

inline bool hitCylinder(const Cylinder& c, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max,
                        double& t, Eigen::Vector3d& n) {
  bool found = false;
  const double ox = o.x() - c.cx, oy = o.y() - c.cy;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-18) {
    const double bh = ox * d.x() + oy * d.y();
    const double cc = ox * ox + oy * oy - c.r * c.r;
    const double disc = bh * bh - a * cc;
    if (disc >= 0 && cc > 0) {  // origin outside the side surface
      const double ts = (-bh - std::sqrt(disc)) / a;
      if (ts > kEps && ts <= t_max) {
        const double z = o.z() + ts * d.z();
        if (z >= c.z0 && z <= c.z1) {
          t = ts;
          n = Eigen::Vector3d(ox + ts * d.x(), oy + ts * d.y(), 0.0) / c.r;
          found = true;
        }
      }
    }
  }
  if (d.z() < 0 && o.z() > c.z1) {  // the top cap
    const double tc = (c.z1 - o.z()) / d.z();
    if (tc > kEps && tc <= t_max && (!found || tc < t)) {
      const double x = ox + tc * d.x(), y = oy + tc * d.y();
      if (x * x + y * y <= c.r * c.r) {
        t = tc;
        n = Eigen::Vector3d::UnitZ();
        found = true;
      }
    }
  }
  return found;
}

inline bool hitSphere(const Sphere& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max,
                      double& t, Eigen::Vector3d& n) {
  const Eigen::Vector3d oc = o - s.c;
  const double bh = oc.dot(d);
  const double cc = oc.squaredNorm() - s.r * s.r;
  if (cc <= 0) return false;  // inside
  const double disc = bh * bh - cc;
  if (disc < 0) return false;
  const double ts = -bh - std::sqrt(disc);
  if (ts <= kEps || ts > t_max) return false;
  t = ts;
  n = (oc + ts * d) / s.r;
  return true;
}

}  // namespace

RayCaster::RayCaster(const World& world, double cell_size) : world_(world), cell_(cell_size) {
  const Eigen::Vector4d b = world.boundsXY();
  lo_ = Eigen::Vector2d(b[0] - 1.0, b[1] - 1.0);
  nx_ = std::max(1, static_cast<int>(std::ceil((b[2] + 1.0 - lo_.x()) / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((b[3] + 1.0 - lo_.y()) / cell_)));
  top_z_ = world.topZ();
  std::vector<std::vector<std::uint32_t>> cells(static_cast<size_t>(nx_) * ny_);
  // `overlaps(i, j)` refines the cells of the bounding rectangle (a turned box covers only some).
  auto add = [&](double x0, double y0, double x1, double y1, std::uint32_t item,
                 const std::function<bool(int, int)>& overlaps = nullptr) {
    const int i0 = std::clamp(static_cast<int>(std::floor((x0 - lo_.x()) / cell_)), 0, nx_ - 1);
    const int i1 = std::clamp(static_cast<int>(std::floor((x1 - lo_.x()) / cell_)), 0, nx_ - 1);
    const int j0 = std::clamp(static_cast<int>(std::floor((y0 - lo_.y()) / cell_)), 0, ny_ - 1);
    const int j1 = std::clamp(static_cast<int>(std::floor((y1 - lo_.y()) / cell_)), 0, ny_ - 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        if (!overlaps || overlaps(i, j)) cells[static_cast<size_t>(j) * nx_ + i].push_back(item);
  };
  box_turns_.reserve(world.boxes.size());
  for (std::uint32_t i = 0; i < world.boxes.size(); ++i) {
    const Box& x = world.boxes[i];
    const Eigen::Vector2d c = 0.5 * (x.lo + x.hi).head<2>(), h = 0.5 * (x.hi - x.lo).head<2>();
    const double cs = std::cos(x.yaw), sn = std::sin(x.yaw);
    const Eigen::Vector2d c_turned(cs * c.x() + sn * c.y(), -sn * c.x() + cs * c.y());  // R(yaw)ᵀ·c
    box_turns_.push_back(BoxTurn{c - c_turned, x.yaw, cs, sn});
    const double ex = std::fabs(cs) * h.x() + std::fabs(sn) * h.y();
    const double ey = std::fabs(sn) * h.x() + std::fabs(cs) * h.y();
    if (x.yaw == 0.0) {
      add(c.x() - ex, c.y() - ey, c.x() + ex, c.y() + ey, encode(kTypeBox, i));
      continue;
    }
    // Separating axes: the cell's own axes hold within the bounding rectangle; test the box's.
    const double margin = 1e-9 * cell_;
    add(c.x() - ex, c.y() - ey, c.x() + ex, c.y() + ey, encode(kTypeBox, i), [&](int ci, int cj) {
      const double gx = lo_.x() + (ci + 0.5) * cell_ - c.x(), gy = lo_.y() + (cj + 0.5) * cell_ - c.y();
      const double r = 0.5 * cell_ * (std::fabs(cs) + std::fabs(sn)) + margin;  // the cell's half extent on either box axis
      return std::fabs(cs * gx + sn * gy) <= h.x() + r && std::fabs(-sn * gx + cs * gy) <= h.y() + r;
    });
  }
  for (std::uint32_t i = 0; i < world.cylinders.size(); ++i) {
    const Cylinder& c = world.cylinders[i];
    add(c.cx - c.r, c.cy - c.r, c.cx + c.r, c.cy + c.r, encode(kTypeCylinder, i));
  }
  for (std::uint32_t i = 0; i < world.spheres.size(); ++i) {
    const Sphere& s = world.spheres[i];
    add(s.c.x() - s.r, s.c.y() - s.r, s.c.x() + s.r, s.c.y() + s.r, encode(kTypeSphere, i));
  }
  cell_start_.assign(cells.size() + 1, 0);
  for (size_t c = 0; c < cells.size(); ++c) cell_start_[c + 1] = cell_start_[c] + cells[c].size();
  cell_items_.reserve(cell_start_.back());
  for (const auto& c : cells) cell_items_.insert(cell_items_.end(), c.begin(), c.end());
}

void RayCaster::testItem(std::uint32_t item, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                         const Eigen::Vector3d& inv_d, TurnedRay& turned, RayHit& best) const {
  const std::uint32_t type = item >> 30, index = item & 0x3FFFFFFFu;
  double t;
  Eigen::Vector3d n;
  switch (type) {
    case kTypeBox: {
      const Box& box = world_.boxes[index];
      if (box.yaw == 0.0) {
        if (hitBox(box, o, inv_d, best.t, t, n) && t < best.t) {
          best.t = t;
          best.kind = SurfaceKind::kBuilding;
          best.normal = n;
        }
        break;
      }
      // A turned box: the slab test on the ray in the box's own frame (a rotation about the
      // vertical through its centre keeps distances, so t is the same).
      const BoxTurn& r = box_turns_[index];
      if (!turned.valid || turned.yaw != r.yaw) {
        turned.yaw = r.yaw;
        turned.valid = true;
        turned.o = Eigen::Vector3d(r.cos_yaw * o.x() + r.sin_yaw * o.y(), -r.sin_yaw * o.x() + r.cos_yaw * o.y(), o.z());
        turned.d = Eigen::Vector3d(r.cos_yaw * d.x() + r.sin_yaw * d.y(), -r.sin_yaw * d.x() + r.cos_yaw * d.y(), d.z());
        turned.inv_d = turned.d.cwiseInverse();
      }
      const Eigen::Vector3d o_box(turned.o.x() + r.offset.x(), turned.o.y() + r.offset.y(), turned.o.z());
      if (hitBox(box, o_box, turned.inv_d, best.t, t, n) && t < best.t) {
        best.t = t;
        best.kind = SurfaceKind::kBuilding;
        best.normal = Eigen::Vector3d(r.cos_yaw * n.x() - r.sin_yaw * n.y(),
                                      r.sin_yaw * n.x() + r.cos_yaw * n.y(), n.z());
      }
      break;
    }
    case kTypeCylinder:
      if (hitCylinder(world_.cylinders[index], o, d, best.t, t, n) && t < best.t) {
        best.t = t;
        best.kind = world_.cylinders[index].kind;
        best.normal = n;
      }
      break;
    default:
      if (hitSphere(world_.spheres[index], o, d, best.t, t, n) && t < best.t) {
        best.t = t;
        best.kind = SurfaceKind::kCrown;
        best.normal = n;
      }
  }
}

bool RayCaster::cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max, RayHit& hit) const {
  RayHit best;
  best.t = t_max;
  if (d.z() < 0) {
    const double tg = (world_.ground_z - o.z()) / d.z();
    if (tg > kEps && tg <= best.t) {
      best.t = tg;
      best.kind = SurfaceKind::kGround;
      best.normal = Eigen::Vector3d::UnitZ();
    }
  }
  const Eigen::Vector3d inv_d = d.cwiseInverse();
  TurnedRay turned;
  // Stop walking once the ray is above everything.
  double t_walk = best.t;
  if (d.z() > 0) t_walk = std::min(t_walk, (top_z_ - o.z()) / d.z());
  if (o.z() > top_z_ && d.z() >= 0) t_walk = -1.0;
  // Clip the ray to the grid's xy rectangle.
  double t_enter = 0.0, t_exit = t_walk;
  const double hi[2] = {lo_.x() + nx_ * cell_, lo_.y() + ny_ * cell_};
  const double lo[2] = {lo_.x(), lo_.y()};
  for (int k = 0; k < 2 && t_enter <= t_exit; ++k) {
    if (std::fabs(d[k]) < 1e-300) {
      if (o[k] < lo[k] || o[k] > hi[k]) t_exit = -1.0;
      continue;
    }
    double a = (lo[k] - o[k]) * inv_d[k], b = (hi[k] - o[k]) * inv_d[k];
    if (a > b) std::swap(a, b);
    t_enter = std::max(t_enter, a);
    t_exit = std::min(t_exit, b);
  }
  if (t_enter <= t_exit && t_exit > 0) {
    const double px = o.x() + t_enter * d.x() - lo_.x(), py = o.y() + t_enter * d.y() - lo_.y();
    int ix = std::clamp(static_cast<int>(px / cell_), 0, nx_ - 1);
    int iy = std::clamp(static_cast<int>(py / cell_), 0, ny_ - 1);
    const int sx = d.x() > 0 ? 1 : -1, sy = d.y() > 0 ? 1 : -1;
    const double inf = std::numeric_limits<double>::infinity();
    double tx = std::fabs(d.x()) < 1e-300 ? inf : ((ix + (sx > 0 ? 1 : 0)) * cell_ - (o.x() - lo_.x())) * inv_d.x();
    double ty = std::fabs(d.y()) < 1e-300 ? inf : ((iy + (sy > 0 ? 1 : 0)) * cell_ - (o.y() - lo_.y())) * inv_d.y();
    const double dtx = std::fabs(cell_ * inv_d.x()), dty = std::fabs(cell_ * inv_d.y());
    while (true) {
      const size_t c = static_cast<size_t>(iy) * nx_ + ix;
      for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) testItem(cell_items_[k], o, d, inv_d, turned, best);
      const double t_cell_exit = std::min(tx, ty);
      if (best.t <= t_cell_exit || t_cell_exit > t_exit) break;
      if (tx < ty) {
        ix += sx;
        tx += dtx;
        if (ix < 0 || ix >= nx_) break;
      } else {
        iy += sy;
        ty += dty;
        if (iy < 0 || iy >= ny_) break;
      }
    }
  }
  if (best.kind == SurfaceKind::kNone) return false;
  hit = best;
  return true;
}

bool RayCaster::castBruteForce(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max,
                               RayHit& hit) const {
  RayHit best;
  best.t = t_max;
  if (d.z() < 0) {
    const double tg = (world_.ground_z - o.z()) / d.z();
    if (tg > kEps && tg <= best.t) {
      best.t = tg;
      best.kind = SurfaceKind::kGround;
      best.normal = Eigen::Vector3d::UnitZ();
    }
  }
  const Eigen::Vector3d inv_d = d.cwiseInverse();
  TurnedRay turned;
  for (std::uint32_t i = 0; i < world_.boxes.size(); ++i) testItem(encode(kTypeBox, i), o, d, inv_d, turned, best);
  for (std::uint32_t i = 0; i < world_.cylinders.size(); ++i) testItem(encode(kTypeCylinder, i), o, d, inv_d, turned, best);
  for (std::uint32_t i = 0; i < world_.spheres.size(); ++i) testItem(encode(kTypeSphere, i), o, d, inv_d, turned, best);
  if (best.kind == SurfaceKind::kNone) return false;
  hit = best;
  return true;
}

}  // namespace vilog::sim
