#include "gnss_generator.h"

#include <cmath>

namespace vilog::sim {

GnssGenerator::GnssGenerator(const GnssSetup& setup, const GeodeticOrigin& origin, const Trajectory& trajectory,
                             double duration_s, Timestamp start_ns, std::uint64_t seed)
    : setup_(setup),
      enu_(origin.lat_deg, origin.lon_deg, origin.h_m),
      trajectory_(trajectory),
      duration_s_(duration_s),
      start_ns_(start_ns),
      rng_(seed, setup.name),
      turn_(Eigen::AngleAxisd(setup.noise_turn_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix()) {}

bool GnssGenerator::next(MeasurementData& out) {
  const Timestamp dt_ns = static_cast<Timestamp>(std::llround(setup_.dt_s * 1e9));
  while (true) {
    const Timestamp stamp = tickStamp(start_ns_, k_, setup_.rate_hz, setup_.phase_s);
    const double t_true = static_cast<double>(stamp + dt_ns - start_ns_) * 1e-9;
    if (t_true > duration_s_ + 1e-9) return false;
    ++k_;
    const Eigen::Vector3d n = turn_ * rng_.normal3();
    const bool outlier = rng_.bernoulli(setup_.outlier_rate);
    const double magnitude = rng_.uniform(setup_.outlier_min_m, setup_.outlier_max_m);
    const double azimuth = rng_.uniform(0.0, 2 * M_PI) + setup_.noise_turn_rad;
    const double elevation = rng_.uniform(-20.0, 35.0) * M_PI / 180.0;
    if (t_true < 0.0) continue;
    const Pose T_w_b = trajectory_.poseAt(t_true);
    Eigen::Vector3d p = T_w_b * setup_.lever_arm;
    if (setup_.noise) {
      p += Eigen::Vector3d(setup_.sigma_en_m * n.x(), setup_.sigma_en_m * n.y(), setup_.sigma_u_m * n.z());
    }
    if (setup_.outages.contains(t_true) || setup_.loss.contains(t_true)) {
      faults_.add(stamp, setup_.loss.contains(t_true) ? "loss" : "outage");
      continue;
    }
    if (outlier && setup_.outlier_rate > 0.0) {
      const Eigen::Vector3d offset = magnitude * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                                                 std::cos(elevation) * std::sin(azimuth),
                                                                 std::sin(elevation));
      p += offset;
      outliers_.push_back(GnssOutlier{stamp, offset});
      faults_.add(stamp, "multipath", {}, offset.norm());
    }
    GnssFix fix;
    fix.stamp = stamp;
    enu_.Reverse(p.x(), p.y(), p.z(), fix.lat_deg, fix.lon_deg, fix.h_m);
    fix.cov_enu = Eigen::Vector3d(setup_.sigma_en_m * setup_.sigma_en_m, setup_.sigma_en_m * setup_.sigma_en_m,
                                  setup_.sigma_u_m * setup_.sigma_u_m)
                      .asDiagonal();
    fix.status = 4;
    out = fix;
    return true;
  }
}

}  // namespace vilog::sim
