#pragma once
#include <Eigen/Core>
#include <set>
#include <tuple>

#include "trajectory.h"
#include "world.h"
#include "world_builder.h"

namespace vilog::sim {

/// The degenerate corridor of the urban scenario (`source.corridor: true`, opt-in so that the
/// default worlds and figures stay as they are): `edges` consecutive streets of the route in a
/// straight line (6 × 100 m between the intersections a and b at its ends), walled on both
/// sides by one continuous 30 m high wall each (the walls close the cross streets between a and
/// b), and nothing else — no building, pole, tree, park or gap — within 100 m of the walls'
/// inner faces (the road landmarks inside stay: they are points on the ground, not geometry).
/// The degenerate stretch is the part of the centreline at least 100 m (the LiDAR's default
/// range) from anything but the walls and the ground: from w/2 + 100 m after a to w/2 + 100 m
/// before b, 380 m. Inside it a LiDAR sees two parallel planes and the ground, which constrain
/// nothing along the corridor.
struct Corridor {
  bool present = false;
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();  // centreline ends
  double half_width_m = 10.0;                                                // centreline to a wall's inner face
  double wall_height_m = 30.0;
  double clearance_m = 100.0;  // nothing but the walls within this of the stretch
  /// True time the vehicle first enters and then leaves the degenerate stretch (−1: never).
  double t_enter_s = -1.0, t_exit_s = -1.0;

  Eigen::Vector2d axis() const { return (b - a).normalized(); }
  /// The stretch along the axis from a: [half_width + clearance, |b − a| − half_width − clearance].
  double stretchStart() const { return half_width_m + clearance_m; }
  double stretchEnd() const { return (b - a).norm() - half_width_m - clearance_m; }
  /// Whether xy lies on the degenerate stretch's part of the street (between the walls).
  bool inStretch(const Eigen::Vector2d& xy) const;
};

/// Places the corridor on the urban route while the route is drawn: a random walk over the
/// intersections of an (n+1) × (n+1) grid. From arc length `search_from_m` on, the first
/// intersection from which the route can go `edges` streets straight on (inside the grid,
/// straight preferred, else a turn; none of the cross streets it closes driven before) starts
/// the corridor; after it, the walk never takes a street the walls close.
class CorridorPlanner {
 public:
  CorridorPlanner(bool enabled, int n, double pitch_m, double search_from_m, int edges = 6);

  /// Whether the corridor is wanted and not yet placed (the walk must go on until it is).
  bool pending() const { return enabled_ && !placed_; }
  /// At intersection (ix, iy), arrived heading `dir` (0 +x, 1 +y, 2 −x, 3 −y) at arc length s:
  /// true when the corridor decides the next direction (starting it, or inside it).
  bool force(int ix, int iy, int dir, double s, int& next);
  /// Whether the walk may take the street from (ix, iy) heading `dir` (not closed by a wall).
  bool allowed(int ix, int iy, int dir) const;
  /// Records the street the walk takes.
  void record(int ix, int iy, int dir);
  /// The corridor placed (present = false when none), times not yet filled.
  Corridor corridor() const;

 private:
  using EdgeKey = std::tuple<int, int, int>;  // lower node x, y, axis
  static EdgeKey key(int ix, int iy, int dir);
  std::set<EdgeKey> closedBy(int ix, int iy, int dir) const;

  bool enabled_;
  int n_, edges_;
  double pitch_, search_from_;
  bool placed_ = false;
  int remaining_ = 0;
  int ax_ = 0, ay_ = 0, dir_ = 0;
  std::set<EdgeKey> used_, closed_;
};

/// Builds the corridor into a finished urban world: removes every building, pole, tree and
/// non-ground landmark within the cleared zone, then adds the two walls through `builder` (its
/// facade density and random stream). Call before builder.finish(). Fills the corridor's
/// stretch times from the trajectory (sampled every 0.1 s over [0, duration_s]).
void buildCorridor(Corridor& corridor, World& world, WorldBuilder& builder, const Trajectory& trajectory,
                   double duration_s);

}  // namespace vilog::sim
