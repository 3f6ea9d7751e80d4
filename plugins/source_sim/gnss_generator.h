#pragma once
#include <cstdint>
#include <vector>

#include <GeographicLib/LocalCartesian.hpp>

#include "random_stream.h"
#include "sensor_setup.h"
#include "stream_generator.h"
#include "trajectory.h"

namespace vilog::sim {

/// A multipath outlier the GNSS stream contains: the fix's stamp and the offset added, ENU m.
struct GnssOutlier {
  Timestamp stamp = 0;
  Eigen::Vector3d offset_enu = Eigen::Vector3d::Zero();
};

/// GNSS fixes of the antenna p_w_b + R_w_b · lever_arm at t_true = t_stamp + dt, with the fix
/// times phase_s after each whole period of the receiver clock; converted to latitude,
/// longitude and ellipsoidal height with GeographicLib's LocalCartesian around the origin;
/// covariance diag(σE², σN², σU²); Gaussian noise; a multipath outlier (a jump of uniform
/// magnitude in [outlier_min_m, outlier_max_m], random azimuth, elevation in [−20°, 35°]) in a
/// fraction outlier_rate of the fixes. No fix during outages or losses (draws still made).
/// faults() lists each multipath outlier (value: its magnitude, m), each fix an outage or a
/// loss removed (a loss wins when both hold).
class GnssGenerator : public StreamGenerator {
 public:
  GnssGenerator(const GnssSetup& setup, const GeodeticOrigin& origin, const Trajectory& trajectory,
                double duration_s, Timestamp start_ns, std::uint64_t seed);

  bool next(MeasurementData& out) override;

  /// The outliers emitted so far.
  const std::vector<GnssOutlier>& outliers() const { return outliers_; }

 private:
  GnssSetup setup_;
  GeographicLib::LocalCartesian enu_;
  const Trajectory& trajectory_;
  double duration_s_;
  Timestamp start_ns_;
  RandomStream rng_;
  Eigen::Matrix3d turn_;  // setup_.noise_turn_rad about up
  long long k_ = 0;
  std::vector<GnssOutlier> outliers_;
};

}  // namespace vilog::sim
