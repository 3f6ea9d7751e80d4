#include "urban_scenario.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "corridor.h"
#include "random_stream.h"
#include "vilog/errors.h"
#include "world_builder.h"

namespace vilog::sim {
namespace {

// One piece of the planar route: a straight line or a circular arc, by arc length.
struct PathPiece {
  double s0 = 0, length = 0;
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  double heading0 = 0;
  double curvature = 0;  // 0: straight; ±1/R: left/right arc
};

class PlanarPath {
 public:
  void addLine(double length) { add(length, 0.0); }
  void addArc(double radius, double sweep) { add(radius * std::fabs(sweep), (sweep > 0 ? 1.0 : -1.0) / radius); }
  void start(const Eigen::Vector2d& p, double heading) {
    end_ = p;
    heading_ = heading;
  }
  double length() const { return pieces_.empty() ? 0.0 : pieces_.back().s0 + pieces_.back().length; }

  // Position, heading and curvature at arc length s.
  void at(double s, Eigen::Vector2d& p, double& heading, double& curvature) const {
    s = std::clamp(s, 0.0, length());
    auto it = std::upper_bound(pieces_.begin(), pieces_.end(), s,
                               [](double v, const PathPiece& piece) { return v < piece.s0; });
    const PathPiece& q = *(it == pieces_.begin() ? it : it - 1);
    const double ds = s - q.s0;
    curvature = q.curvature;
    if (q.curvature == 0.0) {
      heading = q.heading0;
      p = q.start + ds * Eigen::Vector2d(std::cos(q.heading0), std::sin(q.heading0));
    } else {
      const double r = 1.0 / q.curvature;
      heading = q.heading0 + ds * q.curvature;
      p = q.start + r * Eigen::Vector2d(std::sin(heading) - std::sin(q.heading0),
                                        -std::cos(heading) + std::cos(q.heading0));
    }
  }

 private:
  void add(double length, double curvature) {
    PathPiece q;
    q.s0 = this->length();
    q.length = length;
    q.start = end_;
    q.heading0 = heading_;
    q.curvature = curvature;
    pieces_.push_back(q);
    double k;
    at(q.s0 + length, end_, heading_, k);
  }
  std::vector<PathPiece> pieces_;
  Eigen::Vector2d end_ = Eigen::Vector2d::Zero();
  double heading_ = 0;
};

const int kDx[4] = {1, 0, -1, 0};
const int kDy[4] = {0, 1, 0, -1};

}  // namespace

Scenario makeUrbanScenario(const UrbanOptions& o, std::uint64_t seed) {
  Scenario scenario;
  scenario.name = "urban";
  scenario.duration_s = o.duration_s;
  const double P = o.block_pitch_m;
  const int N = o.corridor ? std::max(o.blocks, 12) : o.blocks;  // room for 6 streets in a line anywhere

  // Distance to cover, from the speed profile, sampled at 10 Hz.
  const double h = 0.1;
  const int n_samples = static_cast<int>(std::ceil(o.duration_s / h)) + 1;
  std::vector<double> speed(n_samples), dist(n_samples, 0.0);
  for (int k = 0; k < n_samples; ++k) speed[k] = std::max(0.0, o.speed.at(k * h)) * o.speed_scale;
  for (int k = 1; k < n_samples; ++k) dist[k] = dist[k - 1] + 0.5 * (speed[k] + speed[k - 1]) * h;
  const double needed = dist.back() + 2.0 * P;

  // The route: a random walk over the intersections (no U-turns, inside the grid).
  RandomStream rng(seed, "trajectory");
  int ix = N / 2, iy = N / 2, dir = 0;
  PlanarPath path;
  path.start(Eigen::Vector2d(ix * P - 0.5 * P, iy * P), 0.0);
  std::vector<std::pair<std::pair<int, int>, int>> route_edges;  // (intersection, dir) of each street
  route_edges.push_back({{ix - 1, iy}, 0});
  double pending = 0.5 * P;  // straight length before the next intersection
  const double R = o.corner_radius_m;
  CorridorPlanner corridor(o.corridor, N, P, 0.3 * needed);
  corridor.record(ix - 1, iy, 0);
  auto fits = [&](int cand) {
    const int nx = ix + kDx[cand], ny = iy + kDy[cand];
    return nx >= 0 && nx <= N && ny >= 0 && ny <= N && corridor.allowed(ix, iy, cand);
  };
  while (path.length() + pending < needed || corridor.pending()) {
    if (corridor.pending() && path.length() > needed + 100 * P) {
      throw ConfigError("source.corridor", "a grid where the route finds 6 streets in a line (none found)");
    }
    // At intersection (ix, iy), arriving with `dir`: choose the next direction.
    int next = dir;
    if (!corridor.force(ix, iy, dir, path.length() + pending, next)) {
      for (int attempt = 0; attempt < 16; ++attempt) {
        const double u = rng.uniform();
        const int cand = u < 0.5 ? dir : (u < 0.75 ? (dir + 1) % 4 : (dir + 3) % 4);
        if (fits(cand)) {
          next = cand;
          break;
        }
        next = (dir + 1) % 4;  // fallback: a left turn always fits eventually
      }
      if (o.corridor && !fits(next)) next = fits(dir) ? dir : fits((dir + 1) % 4) ? (dir + 1) % 4 : (dir + 3) % 4;
    }
    corridor.record(ix, iy, next);
    if (next == dir) {
      pending += P;
    } else {
      const double sweep = (next == (dir + 1) % 4) ? M_PI / 2 : -M_PI / 2;
      path.addLine(pending - R);
      path.addArc(R, sweep);
      pending = P - R;
    }
    route_edges.push_back({{ix, iy}, next});
    ix += kDx[next];
    iy += kDy[next];
    dir = next;
  }
  path.addLine(pending);

  // Samples: position and heading from the path; roll and pitch from camber, grade and the
  // vehicle's own accelerations (functions of arc length and speed, so a stop is truly static).
  std::vector<TrajectorySample> samples(n_samples);
  for (int k = 0; k < n_samples; ++k) {
    Eigen::Vector2d p;
    double heading, curvature;
    path.at(dist[k], p, heading, curvature);
    const double s = dist[k];
    const double v = speed[k];
    const double dv = (speed[std::min(k + 1, n_samples - 1)] - speed[std::max(k - 1, 0)]) / (2 * h);
    const double roll = 0.008 * std::sin(2 * M_PI * s / 47.0) + 0.015 * v * v * curvature;
    const double pitch = 0.006 * std::sin(2 * M_PI * s / 61.0 + 1.0) - 0.008 * dv;
    const double z = o.imu_height_m + 0.03 * std::sin(2 * M_PI * s / 23.0);
    samples[k].t = k * h;
    samples[k].p = Eigen::Vector3d(p.x(), p.y(), z);
    samples[k].ypr = Eigen::Vector3d(heading, pitch, roll);
  }
  scenario.length_m = dist.back();
  scenario.trajectory = Trajectory(samples, Eigen::Vector3d(1, -1, -1).asDiagonal());

  // The scene. Blocks (bx, by) span [bx P + w/2, (bx+1) P − w/2] (same in y).
  RandomStream wrng(seed, "world");
  std::set<std::pair<int, int>> open;
  for (int bx = -1; bx <= N; ++bx)
    for (int by = -1; by <= N; ++by)
      if (wrng.bernoulli(o.open_block_ratio)) open.insert({bx, by});
  // One long open stretch on the route: the streets around 40 % of its length, both sides empty.
  const size_t e0 = route_edges.size() * 2 / 5;
  for (size_t e = e0; e < std::min(route_edges.size(), e0 + 3); ++e) {
    const auto [node, d] = route_edges[e];
    const int ax = node.first, ay = node.second;
    if (d == 0 || d == 2) {  // horizontal street y = ay P between x = min..min+1
      const int bx = d == 0 ? ax : ax - 1;
      open.insert({bx, ay - 1});
      open.insert({bx, ay});
    } else {
      const int by = d == 1 ? ay : ay - 1;
      open.insert({ax - 1, by});
      open.insert({ax, by});
    }
  }
  WorldBuilder builder(scenario.world, wrng);
  builder.setFacadeDensity(o.facade_landmark_density);
  const double w2 = 0.5 * o.street_width_m;
  for (int bx = -1; bx <= N; ++bx) {
    for (int by = -1; by <= N; ++by) {
      const Eigen::Vector2d lo(bx * P + w2, by * P + w2), hi((bx + 1) * P - w2, (by + 1) * P - w2);
      if (open.count({bx, by})) {
        if (wrng.bernoulli(0.5)) builder.addPark(lo, hi, 8);  // a few trees; else an empty field
      } else {
        builder.addBlockOfBuildings(lo, hi);
      }
    }
  }
  // Street furniture and road landmarks along every street of the grid.
  for (int i = 0; i <= N; ++i) {
    for (int j = -1; j <= N; ++j) {
      // Vertical street x = iP from y = jP to (j+1)P and horizontal street y = iP likewise.
      builder.addStreet(Eigen::Vector2d(i * P, j * P + w2), Eigen::Vector2d(i * P, (j + 1) * P - w2), w2);
      builder.addStreet(Eigen::Vector2d(j * P + w2, i * P), Eigen::Vector2d((j + 1) * P - w2, i * P), w2);
    }
  }
  builder.addRoadLandmarks(Eigen::Vector2d(-P + w2, -P + w2), Eigen::Vector2d((N + 1) * P - w2, (N + 1) * P - w2),
                           P, w2, o.ground_landmark_density);
  scenario.corridor = corridor.corridor();
  scenario.corridor.half_width_m = w2;
  buildCorridor(scenario.corridor, scenario.world, builder, scenario.trajectory, o.duration_s);
  builder.finish();
  return scenario;
}

}  // namespace vilog::sim
