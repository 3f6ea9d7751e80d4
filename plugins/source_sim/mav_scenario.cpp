#include "mav_scenario.h"

#include <algorithm>
#include <cmath>

#include "random_stream.h"
#include "vilog/constants.h"
#include "vilog/so3.h"
#include "world_builder.h"

namespace vilog::sim {
namespace {

// Quintic smooth step 0 → 1 over [0, 1], C2.
double smoothStep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (10 + x * (-15 + 6 * x));
}

struct YawTurn {
  double t, duration, angle;
};

}  // namespace

Scenario makeMavScenario(double duration_s, std::uint64_t seed, double attitude_sweep_rad) {
  Scenario scenario;
  scenario.name = "mav";
  scenario.duration_s = duration_s;
  RandomStream rng(seed, "trajectory");
  const double t_up = 3.0, t_climb = 5.0;
  const double t_down = std::max(t_up + 2 * t_climb, duration_s - 3.0 - t_climb);
  std::vector<YawTurn> turns;
  for (double t = t_up + t_climb + 4.0; t < t_down - 4.0; t += rng.uniform(8.0, 14.0)) {
    const double sign = rng.bernoulli(0.5) ? 1.0 : -1.0;
    turns.push_back(YawTurn{t, rng.uniform(1.2, 2.0), sign * rng.uniform(M_PI / 2, M_PI)});
  }
  const double w = 2 * M_PI / 40.0, phase = rng.uniform(0.0, 2 * M_PI);
  // 0 on the ground, 1 in the air. On the ground the yaw holds still too (a static start is a
  // static start): the slow yaw wobble comes in with the take-off and goes out with the landing.
  auto flying = [&](double t) {
    return smoothStep((t - t_up) / t_climb) * (1.0 - smoothStep((t - t_down) / t_climb));
  };
  auto position = [&](double t) {
    const double fly = flying(t);
    const double hor = smoothStep((t - t_up - 0.5 * t_climb) / t_climb) *
                       (1.0 - smoothStep((t - t_down + 0.5 * t_climb) / t_climb));
    const double tf = t - t_up;
    return Eigen::Vector3d(hor * 14.0 * std::sin(w * tf), hor * 9.0 * std::sin(2 * w * tf + phase) - hor * 9.0 * std::sin(phase),
                           0.25 + fly * (4.0 + 2.0 * std::sin(0.5 * w * tf) * hor));
  };
  auto yawAt = [&](double t) {
    double yaw = 0.3 * std::sin(0.2 * (t - t_up)) * flying(t);
    for (const auto& turn : turns) yaw += turn.angle * smoothStep((t - turn.t) / turn.duration);
    return yaw;
  };
  const double h = 0.05, e = 1e-3;
  const int n = static_cast<int>(std::ceil(duration_s / h)) + 1;
  std::vector<TrajectorySample> samples(n);
  double prev_yaw = 0.0;
  double length = 0.0;
  Eigen::Vector3d prev_p = position(0.0);
  for (int k = 0; k < n; ++k) {
    const double t = k * h;
    const Eigen::Vector3d p = position(t);
    const Eigen::Vector3d a = (position(t + e) - 2 * p + position(t - e)) / (e * e);
    const double psi = yawAt(t);
    // Thrust along the vehicle's up axis: z_v ∥ a + g.
    const Eigen::Vector3d z = (a + Eigen::Vector3d(0, 0, kGravity)).normalized();
    const Eigen::Vector3d x_c(std::cos(psi), std::sin(psi), 0.0);
    const Eigen::Vector3d y = z.cross(x_c).normalized();
    Eigen::Matrix3d R;
    R << y.cross(z), y, z;
    Eigen::Vector3d ypr = so3::yawPitchRoll(R);
    ypr[0] = prev_yaw + std::remainder(ypr[0] - prev_yaw, 2 * M_PI);
    prev_yaw = ypr[0];
    if (attitude_sweep_rad > 0.0) {
      const double tf = t - t_up;
      ypr[1] += attitude_sweep_rad * flying(t) * std::sin(2 * M_PI * tf / 8.3);
      ypr[2] += attitude_sweep_rad * flying(t) * std::sin(2 * M_PI * tf / 6.0);
    }
    samples[k].t = t;
    samples[k].p = p;
    samples[k].ypr = ypr;
    length += (p - prev_p).norm();
    prev_p = p;
  }
  // The vehicle sits exactly still on the ground at both ends.
  scenario.trajectory = Trajectory(samples, Eigen::Vector3d(1, -1, -1).asDiagonal());
  scenario.length_m = length;

  RandomStream wrng(seed, "world");
  WorldBuilder builder(scenario.world, wrng);
  builder.setFacadeDensity(0.25);
  const double r = 45.0;
  builder.addBlockOfBuildings(Eigen::Vector2d(-r - 30, -r - 30), Eigen::Vector2d(r + 30, -r));
  builder.addBlockOfBuildings(Eigen::Vector2d(-r - 30, r), Eigen::Vector2d(r + 30, r + 30));
  builder.addBlockOfBuildings(Eigen::Vector2d(-r - 30, -r), Eigen::Vector2d(-r, r));
  builder.addBlockOfBuildings(Eigen::Vector2d(r, -r), Eigen::Vector2d(r + 30, r));
  for (int k = 0; k < 10; ++k) {
    const double x = wrng.uniform(-r + 3, r - 3), y = wrng.uniform(-r + 3, r - 3);
    if (std::hypot(x, y) > 25.0) builder.addTree(x, y);
  }
  for (int k = 0; k < 8; ++k) {
    const double a = 2 * M_PI * k / 8;
    builder.addPole(35.0 * std::cos(a), 35.0 * std::sin(a));
  }
  builder.addRoadLandmarks(Eigen::Vector2d(-r, -r), Eigen::Vector2d(r, r), 1e9, 1e9, 0.05);
  builder.finish();
  return scenario;
}

}  // namespace vilog::sim
