#pragma once
#include <Eigen/Core>

#include "random_stream.h"
#include "world.h"

namespace vilog::sim {

/// Fills a World with the pieces scenes are made of — buildings (with landmarks on their
/// facades), poles, trees, parks, road markings — drawing sizes and placements from one random
/// stream (the scene's own, so no sensor changes it).
class WorldBuilder {
 public:
  WorldBuilder(World& world, RandomStream& rng) : world_(world), rng_(rng) {}

  /// Landmarks per m² of facade for the buildings added after this call.
  void setFacadeDensity(double per_m2) { facade_density_ = per_m2; }

  /// One building: a box from the ground, with landmarks on its four vertical faces.
  void addBuilding(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);
  /// A city block [lo, hi] (xy) lined with buildings of random length, depth, height and
  /// set-back along its four sides, with occasional gaps.
  void addBlockOfBuildings(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);
  /// A park: `n_trees` trees scattered over [lo, hi].
  void addPark(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, int n_trees);
  /// A pole (street light) at (x, y): radius 0.12 m, 7 m tall, three landmarks.
  void addPole(double x, double y);
  /// A tree at (x, y): a trunk and a crown, with landmarks on both.
  void addTree(double x, double y);
  /// Poles every ~30 m on both sidewalks of the street from a to b (axis-aligned), sometimes trees.
  void addStreet(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double half_width);
  /// Road-marking landmarks on the ground of the street grid (pitch, half width) inside [lo, hi].
  void addRoadLandmarks(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double pitch,
                        double half_width, double per_m2);
  /// Finalises the world's indices.
  void finish() { world_.finalize(); }

 private:
  int poissonCount(double mean);
  void addLandmark(const Eigen::Vector3d& p) { world_.landmarks.push_back(Landmark{p}); }

  World& world_;
  RandomStream& rng_;
  double facade_density_ = 0.08;
};

}  // namespace vilog::sim
