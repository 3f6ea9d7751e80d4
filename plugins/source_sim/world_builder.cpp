#include "world_builder.h"

#include <algorithm>
#include <cmath>

namespace vilog::sim {

int WorldBuilder::poissonCount(double mean) {
  // Rounded mean with a random fractional part: deterministic and cheap.
  const double base = std::floor(mean);
  return static_cast<int>(base) + (rng_.uniform() < mean - base ? 1 : 0);
}

void WorldBuilder::addBuilding(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  world_.boxes.push_back(Box{lo, hi});
  const double zh = hi.z() - lo.z();
  for (int axis = 0; axis < 2; ++axis) {
    const int other = 1 - axis;
    const double len = hi[other] - lo[other];
    for (int side = 0; side < 2; ++side) {
      const int n = poissonCount(facade_density_ * len * zh);
      for (int k = 0; k < n; ++k) {
        Eigen::Vector3d p;
        p[axis] = side == 0 ? lo[axis] : hi[axis];
        p[other] = rng_.uniform(lo[other], hi[other]);
        p.z() = rng_.uniform(lo.z(), hi.z());
        addLandmark(p);
      }
    }
  }
}

void WorldBuilder::addBlockOfBuildings(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const double g = world_.ground_z;
  // Each side: walk along the block edge placing buildings.
  for (int side = 0; side < 4; ++side) {
    const bool along_x = side % 2 == 0;
    const double start = along_x ? lo.x() : lo.y();
    const double end = along_x ? hi.x() : hi.y();
    double cursor = start + (side >= 2 ? 0.0 : rng_.uniform(0.0, 4.0));
    while (cursor < end - 8.0) {
      if (rng_.bernoulli(0.25)) cursor += rng_.uniform(3.0, 10.0);  // a gap (alley, parking)
      const double length = std::min(rng_.uniform(12.0, 35.0), end - cursor);
      if (length < 6.0) break;
      const double depth = rng_.uniform(12.0, 25.0);
      const double height = rng_.uniform(6.0, 35.0);
      const double setback = rng_.uniform(0.0, 2.5);
      Eigen::Vector3d blo, bhi;
      if (along_x) {
        const bool south = side == 0;
        const double y_edge = south ? lo.y() + setback : hi.y() - setback;
        blo = Eigen::Vector3d(cursor, south ? y_edge : y_edge - depth, g);
        bhi = Eigen::Vector3d(cursor + length, south ? y_edge + depth : y_edge, g + height);
      } else {
        const bool west = side == 1;
        const double x_edge = west ? lo.x() + setback : hi.x() - setback;
        blo = Eigen::Vector3d(west ? x_edge : x_edge - depth, cursor, g);
        bhi = Eigen::Vector3d(west ? x_edge + depth : x_edge, cursor + length, g + height);
      }
      blo.head<2>() = blo.head<2>().cwiseMax(lo);
      bhi.head<2>() = bhi.head<2>().cwiseMin(hi);
      addBuilding(blo, bhi);
      cursor += length;
    }
  }
}

void WorldBuilder::addPark(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, int n_trees) {
  for (int k = 0; k < n_trees; ++k) {
    addTree(rng_.uniform(lo.x() + 3, hi.x() - 3), rng_.uniform(lo.y() + 3, hi.y() - 3));
  }
}

void WorldBuilder::addPole(double x, double y) {
  Cylinder c;
  c.cx = x;
  c.cy = y;
  c.r = 0.12;
  c.z0 = world_.ground_z;
  c.z1 = world_.ground_z + 7.0;
  c.kind = SurfaceKind::kPole;
  world_.cylinders.push_back(c);
  for (int k = 0; k < 3; ++k) {
    const double a = rng_.uniform(0.0, 2 * M_PI);
    addLandmark(Eigen::Vector3d(x + c.r * std::cos(a), y + c.r * std::sin(a), rng_.uniform(c.z0 + 0.5, c.z1)));
  }
}

void WorldBuilder::addTree(double x, double y) {
  Cylinder trunk;
  trunk.cx = x;
  trunk.cy = y;
  trunk.r = rng_.uniform(0.15, 0.3);
  trunk.z0 = world_.ground_z;
  trunk.z1 = world_.ground_z + rng_.uniform(2.5, 3.5);
  trunk.kind = SurfaceKind::kTrunk;
  world_.cylinders.push_back(trunk);
  Sphere crown;
  crown.r = rng_.uniform(1.5, 2.8);
  crown.c = Eigen::Vector3d(x, y, trunk.z1 + 0.8 * crown.r);
  world_.spheres.push_back(crown);
  for (int k = 0; k < 2; ++k) {
    const double a = rng_.uniform(0.0, 2 * M_PI);
    addLandmark(Eigen::Vector3d(x + trunk.r * std::cos(a), y + trunk.r * std::sin(a),
                                rng_.uniform(trunk.z0 + 0.3, trunk.z1 - 0.1)));
  }
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d u = rng_.normal3().normalized();
    if (crown.c.z() + crown.r * u.z() < trunk.z1) continue;  // keep the crown's landmarks above the trunk
    addLandmark(crown.c + crown.r * u);
  }
}

void WorldBuilder::addStreet(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double half_width) {
  const Eigen::Vector2d d = (b - a).normalized();
  const Eigen::Vector2d left(-d.y(), d.x());
  const double length = (b - a).norm();
  for (int side = -1; side <= 1; side += 2) {
    for (double s = rng_.uniform(3.0, 15.0); s < length - 2.0; s += rng_.uniform(25.0, 35.0)) {
      const Eigen::Vector2d p = a + s * d + side * (half_width - 1.5) * left;
      addPole(p.x(), p.y());
      if (rng_.bernoulli(0.3)) {
        const Eigen::Vector2d q = p + rng_.uniform(6.0, 10.0) * d + side * 0.5 * left;
        if ((q - a).dot(d) < length - 2.0) addTree(q.x(), q.y());
      }
    }
  }
}

void WorldBuilder::addRoadLandmarks(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double pitch,
                                    double half_width, double per_m2) {
  const Eigen::Vector2d size = hi - lo;
  const double street_share = std::min(1.0, 2.0 * (2.0 * half_width) / pitch);
  const int n = poissonCount(per_m2 * size.x() * size.y() * street_share);
  int placed = 0;
  for (int attempts = 0; placed < n && attempts < 20 * n + 100; ++attempts) {
    const double x = rng_.uniform(lo.x(), hi.x()), y = rng_.uniform(lo.y(), hi.y());
    const double dx = std::fabs(x - pitch * std::round(x / pitch));
    const double dy = std::fabs(y - pitch * std::round(y / pitch));
    if (dx < half_width - 2.0 || dy < half_width - 2.0) {
      addLandmark(Eigen::Vector3d(x, y, world_.ground_z));
      ++placed;
    }
  }
}

}  // namespace vilog::sim
