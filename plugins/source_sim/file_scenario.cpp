#include "file_scenario.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <GeographicLib/LocalCartesian.hpp>

#include "random_stream.h"
#include "vilog/errors.h"
#include "vilog/so3.h"
#include "world_builder.h"

namespace vilog::sim {
namespace {

struct StampedPose {
  double t;
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
};

std::vector<StampedPose> readPoses(const std::string& path, const std::string& format) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the trajectory file");
  std::vector<StampedPose> poses;
  std::string line;
  int line_no = 0;
  bool have_origin = false;
  GeographicLib::LocalCartesian enu;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    if (format == "euroc") std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream f(line);
    std::vector<double> v;
    double x;
    while (f >> x) v.push_back(x);
    if (v.empty()) continue;
    StampedPose s;
    if (format == "tum") {
      if (v.size() < 8) throw InputError(path + ":" + std::to_string(line_no) + ": expected 't x y z qx qy qz qw'");
      s.t = v[0];
      s.p = Eigen::Vector3d(v[1], v[2], v[3]);
      s.q = Eigen::Quaterniond(v[7], v[4], v[5], v[6]);
    } else if (format == "euroc") {
      if (v.size() < 8) throw InputError(path + ":" + std::to_string(line_no) + ": expected 't_ns, p(3), q_wxyz(4)'");
      s.t = v[0] * 1e-9;
      s.p = Eigen::Vector3d(v[1], v[2], v[3]);
      s.q = Eigen::Quaterniond(v[4], v[5], v[6], v[7]);
    } else {  // urbannav
      if (v.size() < 19) {
        if (poses.empty()) continue;  // header lines
        throw InputError(path + ":" + std::to_string(line_no) + ": expected 19 columns (UrbanNav GT)");
      }
      auto dms = [](double d, double m, double sec) {
        const double sign = d < 0 ? -1.0 : 1.0;
        return sign * (std::fabs(d) + m / 60.0 + sec / 3600.0);
      };
      const double lat = dms(v[3], v[4], v[5]), lon = dms(v[6], v[7], v[8]), h = v[9];
      if (!have_origin) {
        enu.Reset(lat, lon, h);
        have_origin = true;
      }
      enu.Forward(lat, lon, h, s.p.x(), s.p.y(), s.p.z());
      s.t = v[0];
      const double deg = M_PI / 180.0;
      s.q = Eigen::AngleAxisd(M_PI / 2 - v[18] * deg, Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(v[17] * deg, Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(v[16] * deg, Eigen::Vector3d::UnitX());
    }
    s.q.normalize();
    if (!poses.empty() && s.t <= poses.back().t) {
      throw InputError(path + ":" + std::to_string(line_no) + ": time does not increase");
    }
    poses.push_back(s);
  }
  if (poses.size() < 4) throw InputError(path + ": a trajectory file needs at least 4 poses");
  return poses;
}

}  // namespace

Scenario makeFileScenario(const std::string& path, const std::string& format, double duration_s,
                          std::uint64_t seed) {
  const std::vector<StampedPose> poses = readPoses(path, format);
  std::vector<double> gaps;
  for (size_t i = 1; i < poses.size(); ++i) gaps.push_back(poses[i].t - poses[i - 1].t);
  std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
  const double h = std::clamp(gaps[gaps.size() / 2], 0.005, 1.0);
  const double span = poses.back().t - poses.front().t;
  Scenario scenario;
  scenario.name = "file";
  scenario.duration_s = duration_s > 0 ? std::min(duration_s, span) : span;
  const int n = static_cast<int>(std::floor(scenario.duration_s / h)) + 1;
  std::vector<TrajectorySample> samples(n);
  size_t j = 0;
  double prev_yaw = 0.0;
  for (int k = 0; k < n; ++k) {
    const double t = poses.front().t + k * h;
    while (j + 2 < poses.size() && poses[j + 1].t < t) ++j;
    const double f = std::clamp((t - poses[j].t) / (poses[j + 1].t - poses[j].t), 0.0, 1.0);
    samples[k].t = k * h;
    samples[k].p = (1 - f) * poses[j].p + f * poses[j + 1].p;
    Eigen::Vector3d ypr = so3::yawPitchRoll(poses[j].q.slerp(f, poses[j + 1].q).toRotationMatrix());
    if (k > 0) ypr[0] = prev_yaw + std::remainder(ypr[0] - prev_yaw, 2 * M_PI);
    prev_yaw = ypr[0];
    samples[k].ypr = ypr;
  }
  scenario.trajectory = Trajectory(samples, Eigen::Matrix3d::Identity());
  scenario.duration_s = scenario.trajectory.endTime();
  double length = 0.0, z_min = samples[0].p.z();
  Eigen::Vector2d lo = samples[0].p.head<2>(), hi = lo;
  for (int k = 0; k < n; ++k) {
    if (k) length += (samples[k].p - samples[k - 1].p).norm();
    z_min = std::min(z_min, samples[k].p.z());
    lo = lo.cwiseMin(samples[k].p.head<2>());
    hi = hi.cwiseMax(samples[k].p.head<2>());
  }
  scenario.length_m = length;
  scenario.world.ground_z = z_min - 1.5;
  RandomStream wrng(seed, "world");
  WorldBuilder builder(scenario.world, wrng);
  builder.setFacadeDensity(0.1);
  const double cell = 30.0;
  for (double x = lo.x() - 60; x < hi.x() + 60; x += cell) {
    for (double y = lo.y() - 60; y < hi.y() + 60; y += cell) {
      const Eigen::Vector2d blo(x + wrng.uniform(2, 6), y + wrng.uniform(2, 6));
      const Eigen::Vector2d bhi(x + cell - wrng.uniform(2, 6), y + cell - wrng.uniform(2, 6));
      const double height = wrng.uniform(4.0, 25.0);
      bool clear = true;
      for (int k = 0; k < n && clear; k += 2) {
        const Eigen::Vector2d q = samples[k].p.head<2>();
        const Eigen::Vector2d gap = (blo - q).cwiseMax(q - bhi).cwiseMax(0.0);
        clear = gap.norm() >= 6.0;
      }
      if (clear) {
        builder.addBuilding(Eigen::Vector3d(blo.x(), blo.y(), scenario.world.ground_z),
                            Eigen::Vector3d(bhi.x(), bhi.y(), scenario.world.ground_z + height));
      }
    }
  }
  builder.addRoadLandmarks(lo.array() - 20.0, hi.array() + 20.0, 1e9, 1e9, 0.02);
  builder.finish();
  return scenario;
}

}  // namespace vilog::sim
