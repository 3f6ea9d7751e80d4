#include "corridor.h"

#include <algorithm>
#include <cmath>

namespace vilog::sim {
namespace {

const int kDx[4] = {1, 0, -1, 0};
const int kDy[4] = {0, 1, 0, -1};

}  // namespace

bool Corridor::inStretch(const Eigen::Vector2d& xy) const {
  if (!present) return false;
  const Eigen::Vector2d d = axis();
  const Eigen::Vector2d r = xy - a;
  const double along = r.dot(d), lateral = d.x() * r.y() - d.y() * r.x();
  return along >= stretchStart() && along <= stretchEnd() && std::fabs(lateral) < half_width_m;
}

CorridorPlanner::CorridorPlanner(bool enabled, int n, double pitch_m, double search_from_m, int edges)
    : enabled_(enabled), n_(n), edges_(edges), pitch_(pitch_m), search_from_(search_from_m) {}

CorridorPlanner::EdgeKey CorridorPlanner::key(int ix, int iy, int dir) {
  const int jx = ix + kDx[dir], jy = iy + kDy[dir];
  return {std::min(ix, jx), std::min(iy, jy), dir % 2};
}

std::set<CorridorPlanner::EdgeKey> CorridorPlanner::closedBy(int ix, int iy, int dir) const {
  std::set<EdgeKey> out;
  for (int i = 1; i < edges_; ++i) {
    const int qx = ix + i * kDx[dir], qy = iy + i * kDy[dir];
    out.insert(key(qx, qy, (dir + 1) % 4));
    out.insert(key(qx, qy, (dir + 3) % 4));
  }
  return out;
}

bool CorridorPlanner::force(int ix, int iy, int dir, double s, int& next) {
  if (!enabled_) return false;
  if (remaining_ > 0) {
    --remaining_;
    next = dir_;
    return true;
  }
  if (placed_ || s < search_from_) return false;
  for (int cand : {dir, (dir + 1) % 4, (dir + 3) % 4}) {
    const int ex = ix + edges_ * kDx[cand], ey = iy + edges_ * kDy[cand];
    if (ex < 0 || ex > n_ || ey < 0 || ey > n_) continue;
    const std::set<EdgeKey> closed = closedBy(ix, iy, cand);
    if (std::any_of(closed.begin(), closed.end(), [this](const EdgeKey& k) { return used_.count(k) > 0; })) continue;
    placed_ = true;
    ax_ = ix;
    ay_ = iy;
    dir_ = cand;
    remaining_ = edges_ - 1;
    closed_ = closed;
    next = cand;
    return true;
  }
  return false;
}

bool CorridorPlanner::allowed(int ix, int iy, int dir) const { return !closed_.count(key(ix, iy, dir)); }

void CorridorPlanner::record(int ix, int iy, int dir) { used_.insert(key(ix, iy, dir)); }

Corridor CorridorPlanner::corridor() const {
  Corridor c;
  c.present = placed_;
  if (!placed_) return c;
  c.a = pitch_ * Eigen::Vector2d(ax_, ay_);
  c.b = pitch_ * Eigen::Vector2d(ax_ + edges_ * kDx[dir_], ay_ + edges_ * kDy[dir_]);
  return c;
}

void buildCorridor(Corridor& c, World& world, WorldBuilder& builder, const Trajectory& trajectory, double duration_s) {
  if (!c.present) return;
  const Eigen::Vector2d d = c.axis(), left(-d.y(), d.x());
  const double length = (c.b - c.a).norm();
  const double w = c.half_width_m;
  // The cleared zone in (along, lateral) from a: between the cross streets at the ends, and
  // the clearance beyond each wall's inner face.
  const double lo = w, hi = length - w, side = w + c.clearance_m;
  auto local = [&](double x, double y) {
    const Eigen::Vector2d r = Eigen::Vector2d(x, y) - c.a;
    return Eigen::Vector2d(r.dot(d), r.dot(left));
  };
  auto overlaps = [&](const Eigen::Vector2d& p, double margin) {
    return p.x() > lo - margin && p.x() < hi + margin && std::fabs(p.y()) < side + margin;
  };
  auto& boxes = world.boxes;
  boxes.erase(std::remove_if(boxes.begin(), boxes.end(),
                             [&](const Box& b) {
                               const Eigen::Vector2d p0 = local(b.lo.x(), b.lo.y()), p1 = local(b.hi.x(), b.hi.y());
                               const Eigen::Vector2d mn = p0.cwiseMin(p1), mx = p0.cwiseMax(p1);
                               return mx.x() > lo && mn.x() < hi && mx.y() > -side && mn.y() < side;
                             }),
              boxes.end());
  auto& cyl = world.cylinders;
  cyl.erase(std::remove_if(cyl.begin(), cyl.end(), [&](const Cylinder& k) { return overlaps(local(k.cx, k.cy), k.r); }),
            cyl.end());
  auto& sph = world.spheres;
  sph.erase(
      std::remove_if(sph.begin(), sph.end(), [&](const Sphere& s) { return overlaps(local(s.c.x(), s.c.y()), s.r); }),
      sph.end());
  auto& lms = world.landmarks;
  lms.erase(std::remove_if(lms.begin(), lms.end(),
                           [&](const Landmark& l) {
                             const Eigen::Vector2d p = local(l.p_w.x(), l.p_w.y());
                             const bool road = l.p_w.z() == world.ground_z && std::fabs(p.y()) < w;
                             return overlaps(p, 0.0) && !road;
                           }),
            lms.end());
  // The walls: one box each side, 1 m thick, along the whole zone.
  for (int s = -1; s <= 1; s += 2) {
    const Eigen::Vector2d p0 = c.a + lo * d + s * w * left, p1 = c.a + hi * d + s * (w + 1.0) * left;
    builder.addBuilding(
        Eigen::Vector3d(std::min(p0.x(), p1.x()), std::min(p0.y(), p1.y()), world.ground_z),
        Eigen::Vector3d(std::max(p0.x(), p1.x()), std::max(p0.y(), p1.y()), world.ground_z + c.wall_height_m));
  }
  // When the vehicle is on the stretch (its first pass).
  for (long long k = 0; k * 0.1 <= duration_s + 1e-9; ++k) {
    const double t = static_cast<double>(k) * 0.1;
    const bool in = c.inStretch(trajectory.poseAt(t).p.head<2>());
    if (in && c.t_enter_s < 0) c.t_enter_s = t;
    if (!in && c.t_enter_s >= 0) {
      c.t_exit_s = t;
      break;
    }
  }
  if (c.t_enter_s >= 0 && c.t_exit_s < 0) c.t_exit_s = duration_s;
}

}  // namespace vilog::sim
