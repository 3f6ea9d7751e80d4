#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "world.h"

namespace vilog::sim {

/// The first surface a ray meets: distance along the (unit) direction, what it hit, and the
/// outward surface normal there.
struct RayHit {
  double t = 0.0;
  SurfaceKind kind = SurfaceKind::kNone;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};

/// Casts rays against a World through a uniform xy grid (the scene is 2.5-D: everything stands
/// on the ground): each cell lists the primitives overlapping it; a ray walks the cells it
/// crosses (Amanatides–Woo 2-D DDA) and stops at the first cell whose exit lies beyond the
/// nearest hit found so far, or when it climbs above the tallest primitive. The ground plane is
/// intersected analytically. The World must outlive the caster.
class RayCaster {
 public:
  explicit RayCaster(const World& world, double cell_size = 8.0);

  /// The nearest hit of the ray o + t·d, t in (0, t_max] (d unit length); false when none.
  bool cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max, RayHit& hit) const;

  /// The same answer by testing every primitive (for tests and as the benchmark's baseline).
  bool castBruteForce(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max, RayHit& hit) const;

 private:
  // A box's turn (Box::yaw) about its centre c: the ray in the box's own frame is
  // R(yaw)ᵀ·o + offset with offset = c − R(yaw)ᵀ·c, so the turned ray is computed once per yaw
  // (a scene's boxes share one, usually) and moved per box by its offset.
  struct BoxTurn {
    Eigen::Vector2d offset;
    double yaw, cos_yaw, sin_yaw;
  };
  // The ray turned by R(yaw)ᵀ, for the yaw it was last computed for.
  struct TurnedRay {
    double yaw = 0.0;
    bool valid = false;
    Eigen::Vector3d o, d, inv_d;
  };

  void testItem(std::uint32_t item, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                const Eigen::Vector3d& inv_d, TurnedRay& turned, RayHit& best) const;

  const World& world_;
  std::vector<BoxTurn> box_turns_;  // by box index
  double cell_;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero();
  int nx_ = 0, ny_ = 0;
  double top_z_ = 0.0;
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> cell_items_;  // (type << 30) | index
};

}  // namespace vilog::sim
