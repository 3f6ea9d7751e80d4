#include "landmark_patches.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace vilog::sim {
namespace {

// The surface a point lies on: its outward normal and radius of curvature (inf when flat).
struct SurfaceAt {
  double distance = std::numeric_limits<double>::infinity();
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double curvature_radius = std::numeric_limits<double>::infinity();
};

void consider(SurfaceAt& best, double d, const Eigen::Vector3d& n, double rc) {
  if (d < best.distance) best = SurfaceAt{d, n, rc};
}

// Brute force over the primitives whose xy extent (grown by 0.1 m) contains p (the caller
// prefilters by a grid); the ground always counts.
class SurfaceFinder {
 public:
  explicit SurfaceFinder(const World& w) : world_(w) {
    const Eigen::Vector4d b = w.boundsXY();
    lo_ = Eigen::Vector2d(b[0] - 1.0, b[1] - 1.0);
    nx_ = std::max(1, static_cast<int>(std::ceil((b[2] + 1.0 - lo_.x()) / kCell)));
    ny_ = std::max(1, static_cast<int>(std::ceil((b[3] + 1.0 - lo_.y()) / kCell)));
    cells_.resize(static_cast<size_t>(nx_) * ny_);
    auto add = [&](double x0, double y0, double x1, double y1, std::uint32_t item) {
      const int i0 = std::clamp(static_cast<int>(std::floor((x0 - 0.1 - lo_.x()) / kCell)), 0, nx_ - 1);
      const int i1 = std::clamp(static_cast<int>(std::floor((x1 + 0.1 - lo_.x()) / kCell)), 0, nx_ - 1);
      const int j0 = std::clamp(static_cast<int>(std::floor((y0 - 0.1 - lo_.y()) / kCell)), 0, ny_ - 1);
      const int j1 = std::clamp(static_cast<int>(std::floor((y1 + 0.1 - lo_.y()) / kCell)), 0, ny_ - 1);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) cells_[static_cast<size_t>(j) * nx_ + i].push_back(item);
    };
    for (std::uint32_t i = 0; i < w.boxes.size(); ++i) {
      const Box& x = w.boxes[i];
      const Eigen::Vector2d c = 0.5 * (x.lo + x.hi).head<2>(), h = 0.5 * (x.hi - x.lo).head<2>();
      const double e = h.norm();
      add(c.x() - e, c.y() - e, c.x() + e, c.y() + e, i);
    }
    const auto nb = static_cast<std::uint32_t>(w.boxes.size());
    for (std::uint32_t i = 0; i < w.cylinders.size(); ++i) {
      const Cylinder& c = w.cylinders[i];
      add(c.cx - c.r, c.cy - c.r, c.cx + c.r, c.cy + c.r, nb + i);
    }
    const auto nc = nb + static_cast<std::uint32_t>(w.cylinders.size());
    for (std::uint32_t i = 0; i < w.spheres.size(); ++i) {
      const Sphere& s = w.spheres[i];
      add(s.c.x() - s.r, s.c.y() - s.r, s.c.x() + s.r, s.c.y() + s.r, nc + i);
    }
  }

  SurfaceAt at(const Eigen::Vector3d& p) const {
    SurfaceAt best;
    consider(best, std::fabs(p.z() - world_.ground_z), Eigen::Vector3d::UnitZ(), std::numeric_limits<double>::infinity());
    const int i = std::clamp(static_cast<int>(std::floor((p.x() - lo_.x()) / kCell)), 0, nx_ - 1);
    const int j = std::clamp(static_cast<int>(std::floor((p.y() - lo_.y()) / kCell)), 0, ny_ - 1);
    const auto nb = world_.boxes.size(), nc = nb + world_.cylinders.size();
    for (std::uint32_t item : cells_[static_cast<size_t>(j) * nx_ + i]) {
      if (item < nb) {
        const Box& b = world_.boxes[item];
        const Eigen::Vector3d c = 0.5 * (b.lo + b.hi);
        const Eigen::Rotation2Dd R(b.yaw);
        Eigen::Vector3d q = p;
        q.head<2>() = c.head<2>() + R.inverse() * (p - c).head<2>();
        // Each face: distance to its plane where q lies within the face's extent.
        for (int axis = 0; axis < 3; ++axis) {
          for (int side = 0; side < 2; ++side) {
            const double plane = side == 0 ? b.lo[axis] : b.hi[axis];
            bool inside = true;
            for (int k = 0; k < 3; ++k) {
              if (k != axis && (q[k] < b.lo[k] - 1e-6 || q[k] > b.hi[k] + 1e-6)) inside = false;
            }
            if (!inside) continue;
            Eigen::Vector3d n = Eigen::Vector3d::Zero();
            n[axis] = side == 0 ? -1.0 : 1.0;
            n.head<2>() = R * Eigen::Vector2d(n.head<2>());
            consider(best, std::fabs(q[axis] - plane), n, std::numeric_limits<double>::infinity());
          }
        }
      } else if (item < nc) {
        const Cylinder& c = world_.cylinders[item - nb];
        const Eigen::Vector2d r(p.x() - c.cx, p.y() - c.cy);
        if (p.z() >= c.z0 - 1e-6 && p.z() <= c.z1 + 1e-6 && r.norm() > 1e-9) {
          consider(best, std::fabs(r.norm() - c.r), Eigen::Vector3d(r.x(), r.y(), 0.0).normalized(), c.r);
        }
        if (r.norm() <= c.r + 1e-6) consider(best, std::fabs(p.z() - c.z1), Eigen::Vector3d::UnitZ(), std::numeric_limits<double>::infinity());
      } else {
        const Sphere& s = world_.spheres[item - nc];
        const Eigen::Vector3d r = p - s.c;
        if (r.norm() > 1e-9) consider(best, std::fabs(r.norm() - s.r), r.normalized(), s.r);
      }
    }
    return best;
  }

 private:
  static constexpr double kCell = 10.0;
  const World& world_;
  Eigen::Vector2d lo_;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<std::uint32_t>> cells_;
};

std::uint64_t packCell(std::int64_t i, std::int64_t j, std::int64_t k) {
  const auto m = [](std::int64_t v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1FFFFFu; };
  return (m(i) << 42) | (m(j) << 21) | m(k);
}

}  // namespace

LandmarkPatches::LandmarkPatches(const World& world, double max_radius_m) : cell_(2.0 * max_radius_m) {
  const SurfaceFinder finder(world);
  patches_.resize(world.landmarks.size());
  // Nearest other landmark: only distances below max_radius / 0.45 matter.
  const double reach = max_radius_m / 0.45;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> near;
  auto cellOf = [](const Eigen::Vector3d& p, double h, std::int64_t& i, std::int64_t& j, std::int64_t& k) {
    i = static_cast<std::int64_t>(std::floor(p.x() / h));
    j = static_cast<std::int64_t>(std::floor(p.y() / h));
    k = static_cast<std::int64_t>(std::floor(p.z() / h));
  };
  for (std::uint32_t id = 0; id < world.landmarks.size(); ++id) {
    std::int64_t i, j, k;
    cellOf(world.landmarks[id].p_w, reach, i, j, k);
    near[packCell(i, j, k)].push_back(id);
  }
  for (std::uint32_t id = 0; id < world.landmarks.size(); ++id) {
    const Eigen::Vector3d& p = world.landmarks[id].p_w;
    LandmarkPatch& patch = patches_[id];
    patch.p_w = p;
    const SurfaceAt s = finder.at(p);
    patch.n_w = s.n;
    const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    Eigen::Vector3d e1 = up.cross(s.n);
    if (e1.norm() < 0.2) e1 = Eigen::Vector3d::UnitX() - s.n * s.n.x();  // ground, caps, a crown's top
    patch.e1_w = e1.normalized();
    patch.e2_w = s.n.cross(patch.e1_w);
    double nn = std::numeric_limits<double>::infinity();
    std::int64_t i, j, k;
    cellOf(p, reach, i, j, k);
    for (std::int64_t di = -1; di <= 1; ++di)
      for (std::int64_t dj = -1; dj <= 1; ++dj)
        for (std::int64_t dk = -1; dk <= 1; ++dk) {
          auto it = near.find(packCell(i + di, j + dj, k + dk));
          if (it == near.end()) continue;
          for (std::uint32_t other : it->second) {
            if (other != id) nn = std::min(nn, (world.landmarks[other].p_w - p).norm());
          }
        }
    patch.radius_m = std::min({max_radius_m, 0.45 * nn, 0.6 * s.curvature_radius});
  }
  for (std::uint32_t id = 0; id < patches_.size(); ++id) {
    const LandmarkPatch& patch = patches_[id];
    if (!(patch.radius_m > 0.0)) continue;
    const Eigen::Vector3d lo = patch.p_w.array() - patch.radius_m, hi = patch.p_w.array() + patch.radius_m;
    std::int64_t i0, j0, k0, i1, j1, k1;
    cellOf(lo, cell_, i0, j0, k0);
    cellOf(hi, cell_, i1, j1, k1);
    for (std::int64_t i = i0; i <= i1; ++i)
      for (std::int64_t j = j0; j <= j1; ++j)
        for (std::int64_t k = k0; k <= k1; ++k) cells_[packCell(i, j, k)].push_back(id);
  }
}

std::uint64_t LandmarkPatches::key(const Eigen::Vector3d& p) const {
  return packCell(static_cast<std::int64_t>(std::floor(p.x() / cell_)), static_cast<std::int64_t>(std::floor(p.y() / cell_)),
                  static_cast<std::int64_t>(std::floor(p.z() / cell_)));
}

std::int64_t LandmarkPatches::find(const Eigen::Vector3d& p_w, const Eigen::Vector3d& n_w) const {
  auto it = cells_.find(key(p_w));
  if (it == cells_.end()) return -1;
  for (std::uint32_t id : it->second) {
    const LandmarkPatch& patch = patches_[id];
    const Eigen::Vector3d d = p_w - patch.p_w;
    if (d.squaredNorm() >= patch.radius_m * patch.radius_m) continue;
    if (n_w.dot(patch.n_w) < 0.5 || std::fabs(d.dot(patch.n_w)) > 0.3 * patch.radius_m) continue;
    return id;
  }
  return -1;
}

}  // namespace vilog::sim
