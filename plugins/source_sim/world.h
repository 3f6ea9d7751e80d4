#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace vilog::sim {

/// What a surface is, for LiDAR intensity and for the docs of a scene.
enum class SurfaceKind : std::uint8_t { kNone = 0, kGround, kBuilding, kPole, kTrunk, kCrown };

/// A box (a building): facades are its vertical faces. [lo, hi] are its extents before it is
/// turned by `yaw` (rad) about the vertical line through its centre; yaw = 0 is axis-aligned.
struct Box {
  Eigen::Vector3d lo, hi;
  double yaw = 0.0;
};

/// A vertical cylinder (a pole or a tree trunk) from z0 to z1, with a top cap.
struct Cylinder {
  double cx = 0, cy = 0, r = 0, z0 = 0, z1 = 0;
  SurfaceKind kind = SurfaceKind::kPole;
};

/// A sphere (a tree crown).
struct Sphere {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double r = 0;
};

/// A visual landmark: a point on a surface, identified by its index in World::landmarks.
struct Landmark {
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();
};

/// The static scene of a scenario in the ENU world frame: the ground plane z = ground_z,
/// buildings, poles, trees, and visual landmarks lying exactly on those surfaces. Landmarks are
/// indexed by a uniform xy grid for the camera's range queries (built by finalize()).
class World {
 public:
  double ground_z = 0.0;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  std::vector<Sphere> spheres;
  std::vector<Landmark> landmarks;

  /// Builds the landmark grid (cell size in m). Call once after filling the vectors.
  void finalize(double cell_size = 10.0);

  /// The ids of the landmarks in the grid cells that intersect the xy disc (centre, radius),
  /// in increasing id order within each cell, cells in row order: a superset of those in range.
  void landmarksNear(const Eigen::Vector3d& centre, double radius, std::vector<std::uint32_t>& out) const;

  /// The distance from p to the nearest surface of the world (brute force: for tests).
  double distanceToSurface(const Eigen::Vector3d& p) const;

  /// Turns the whole scene by `angle` (rad, counter-clockwise seen from above) about the
  /// vertical line through `pivot` (x, y): boxes, cylinders, spheres and landmarks (ids kept),
  /// then rebuilds the landmark grid. A RayCaster must be built after this.
  void rotateAbout(const Eigen::Vector2d& pivot, double angle);

  /// The xy bounds of everything but the ground (min x, min y, max x, max y) and the top height.
  Eigen::Vector4d boundsXY() const;
  double topZ() const;

 private:
  double cell_ = 10.0;
  Eigen::Vector2d grid_lo_ = Eigen::Vector2d::Zero();
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> cell_items_;
};

}  // namespace vilog::sim
