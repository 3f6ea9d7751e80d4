#include "lidar_generator.h"

#include <cmath>

#include "random_stream.h"

namespace vilog::sim {
namespace {

float intensityOf(SurfaceKind kind, double cos_incidence) {
  double albedo = 0.3;
  switch (kind) {
    case SurfaceKind::kGround: albedo = 0.15; break;
    case SurfaceKind::kBuilding: albedo = 0.45; break;
    case SurfaceKind::kPole: albedo = 0.8; break;
    case SurfaceKind::kTrunk: albedo = 0.25; break;
    case SurfaceKind::kCrown: albedo = 0.35; break;
    case SurfaceKind::kNone: albedo = 0.5; break;  // a moving object
    default: break;
  }
  return static_cast<float>(255.0 * albedo * std::fabs(cos_incidence));
}

}  // namespace

LidarGenerator::LidarGenerator(const LidarSetup& setup, const Trajectory& trajectory, const RayCaster& caster,
                               double duration_s, Timestamp start_ns, std::uint64_t seed,
                               const LidarFaults& faults, double ground_z)
    : setup_(setup),
      trajectory_(trajectory),
      caster_(caster),
      duration_s_(duration_s),
      start_ns_(start_ns),
      rng_(seed, setup.name),
      spurious_rate_(setup.noise ? faults.spurious_rate : 0.0),
      spurious_seed_(streamSeed(seed, setup.name + "/spurious")) {
  for (const auto& o : faults.moving_objects) objects_.emplace_back(o, trajectory, ground_z);
  directions_l_.reserve(static_cast<size_t>(setup_.beams) * setup_.columns);
  for (int j = 0; j < setup_.columns; ++j) {
    const double az = 2 * M_PI * j / setup_.columns;
    for (int r = 0; r < setup_.beams; ++r) {
      const double el = (setup_.beams == 1 ? 0.5 * (setup_.fov_up_deg + setup_.fov_down_deg)
                                           : setup_.fov_down_deg + (setup_.fov_up_deg - setup_.fov_down_deg) * r /
                                                                       (setup_.beams - 1)) *
                        M_PI / 180.0;
      directions_l_.emplace_back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    }
  }
}

bool LidarGenerator::next(MeasurementData& out) {
  const Timestamp dt_ns = static_cast<Timestamp>(std::llround(setup_.dt_s * 1e9));
  const double sweep_s = 1.0 / setup_.rate_hz;
  while (true) {
    const Timestamp stamp = tickStamp(start_ns_, k_, setup_.rate_hz);
    const double t0 = static_cast<double>(stamp + dt_ns - start_ns_) * 1e-9;
    if (t0 + sweep_s > duration_s_ + 1e-9) return false;
    const auto sweep = static_cast<std::uint64_t>(k_++);
    if (t0 < 0.0) continue;
    if (setup_.loss.contains(t0) || setup_.loss.contains(t0 + sweep_s)) {
      faults_.add(stamp, "loss");
      continue;
    }
    PointCloud cloud;
    cloud.stamp = stamp;
    cloud.points.reserve(directions_l_.size());
    std::vector<std::vector<std::uint64_t>> on_object(objects_.size());
    std::vector<std::uint64_t> spurious;
    std::vector<const MovingBox*> present;
    for (int j = 0; j < setup_.columns; ++j) {
      const float offset = static_cast<float>(sweep_s * j / setup_.columns);
      const double t = t0 + static_cast<double>(offset);
      const Pose T_w_l = trajectory_.poseAt(t) * setup_.T_b_l;
      const Eigen::Matrix3d R_w_l = T_w_l.q.toRotationMatrix();
      present.clear();
      for (const auto& o : objects_) present.push_back(o.present(t) ? &o : nullptr);
      for (int r = 0; r < setup_.beams; ++r) {
        const size_t ray = static_cast<size_t>(j) * setup_.beams + r;
        const Eigen::Vector3d& d_l = directions_l_[ray];
        const Eigen::Vector3d d_w = R_w_l * d_l;
        RayHit hit;
        const double noise = rng_.normal();
        bool got = caster_.cast(T_w_l.p, d_w, setup_.max_range_m, hit);
        int object = -1;
        for (size_t i = 0; i < present.size(); ++i) {
          double s = 0.0;
          Eigen::Vector3d n;
          if (present[i] && present[i]->cast(t, T_w_l.p, d_w, got ? hit.t : setup_.max_range_m, s, n) &&
              (!got || s < hit.t)) {
            got = true;
            hit.t = s;
            hit.normal = n;
            hit.kind = SurfaceKind::kNone;
            object = static_cast<int>(i);
          }
        }
        if (!got || hit.t < setup_.min_range_m) continue;
        double range = hit.t + (setup_.noise ? setup_.range_noise_m * noise : 0.0);
        float intensity = intensityOf(hit.kind, hit.normal.dot(d_w));
        const std::uint64_t index = cloud.points.size();
        if (spurious_rate_ > 0.0 && hashUniform(spurious_seed_, sweep, ray) < spurious_rate_) {
          range = setup_.min_range_m + (setup_.max_range_m - setup_.min_range_m) * hashUniform(spurious_seed_, sweep, ray, 1);
          intensity = static_cast<float>(25.5 * hashUniform(spurious_seed_, sweep, ray, 2));
          spurious.push_back(index);
        }
        if (object >= 0) on_object[object].push_back(index);
        LidarPoint p;
        p.x = static_cast<float>(range * d_l.x());
        p.y = static_cast<float>(range * d_l.y());
        p.z = static_cast<float>(range * d_l.z());
        p.intensity = intensity;
        p.time_offset_s = offset;
        p.ring = static_cast<std::uint16_t>(r);
        cloud.points.push_back(p);
      }
    }
    for (size_t i = 0; i < on_object.size(); ++i) {
      if (!on_object[i].empty()) faults_.add(stamp, "moving_object", std::move(on_object[i]), static_cast<double>(i));
    }
    if (!spurious.empty()) faults_.add(stamp, "spurious", std::move(spurious));
    out = std::move(cloud);
    return true;
  }
}

}  // namespace vilog::sim
