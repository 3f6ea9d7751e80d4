#pragma once
// Shared by the IMU tests: an analytic trajectory with exact derivatives, and the noise-free
// (or noisy) IMU readings it produces under vilog's conventions.
#include <cmath>
#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "imu_noise.h"
#include "preintegration.h"
#include "vilog/constants.h"
#include "vilog/measurements/imu_sample.h"
#include "vilog/so3.h"
#include "vilog/time.h"

namespace vilog::imu::testing {

/// The exact kinematic state of the analytic trajectory at one time.
struct TruthState {
  Eigen::Vector3d p, v, a;
  Eigen::Matrix3d R;
  Eigen::Vector3d omega_b;
};

/// A smooth 3-D motion: each position axis a sum of sines, Euler angles (z-y-x) sines around
/// a front-right-down attitude (roll π), so the body is upside-down relative to w as on the
/// i2Nav platform. Everything is differentiated analytically.
class AnalyticTrajectory {
 public:
  TruthState at(double t) const {
    TruthState s;
    const Eigen::Vector3d amp(3.0, 2.0, 0.5), w(0.9, 1.3, 2.1), ph(0.2, 0.7, 1.1);
    for (int k = 0; k < 3; ++k) {
      const double arg = w[k] * t + ph[k];
      s.p[k] = amp[k] * std::sin(arg) + (k == 0 ? 2.0 * t : 0.0);
      s.v[k] = amp[k] * w[k] * std::cos(arg) + (k == 0 ? 2.0 : 0.0);
      s.a[k] = -amp[k] * w[k] * w[k] * std::sin(arg);
    }
    // yaw ψ, pitch θ, roll φ and their rates.
    const double psi = 0.8 * std::sin(0.7 * t) + 0.3, dpsi = 0.56 * std::cos(0.7 * t);
    const double th = 0.2 * std::sin(1.1 * t + 0.4), dth = 0.22 * std::cos(1.1 * t + 0.4);
    const double phi = M_PI + 0.15 * std::sin(1.7 * t), dphi = 0.255 * std::cos(1.7 * t);
    s.R = (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
           Eigen::AngleAxisd(th, Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()))
              .toRotationMatrix();
    // ω_b for R = Rz(ψ) Ry(θ) Rx(φ).
    s.omega_b << dphi - dpsi * std::sin(th),
        dth * std::cos(phi) + dpsi * std::cos(th) * std::sin(phi),
        -dth * std::sin(phi) + dpsi * std::cos(th) * std::cos(phi);
    return s;
  }

  /// The noise-free reading at t: ω_b and f_b = Rᵀ (a + [0, 0, g]).
  ImuSample reading(Timestamp stamp) const {
    const TruthState s = at(toSeconds(stamp));
    ImuSample m;
    m.stamp = stamp;
    m.gyro_b = s.omega_b;
    m.accel_b = s.R.transpose() * (s.a + Eigen::Vector3d(0, 0, kGravity));
    return m;
  }

  NavState nav(double t, const Eigen::Vector3d& ba = Eigen::Vector3d::Zero(),
               const Eigen::Vector3d& bg = Eigen::Vector3d::Zero()) const {
    const TruthState s = at(t);
    NavState n;
    n.p_w_b = s.p;
    n.v_w = s.v;
    n.q_w_b = Eigen::Quaterniond(s.R).normalized();
    n.bias_accel = ba;
    n.bias_gyro = bg;
    return n;
  }
};

/// Readings every `period` ns from t0 to t1 inclusive.
inline std::vector<ImuSample> readings(const AnalyticTrajectory& traj, Timestamp t0, Timestamp t1,
                                       Timestamp period) {
  std::vector<ImuSample> out;
  for (Timestamp t = t0; t <= t1; t += period) out.push_back(traj.reading(t));
  return out;
}

/// Pre-integrates consecutive readings (mid-point).
inline Preintegration integrateAll(const std::vector<ImuSample>& samples, const ImuNoise& noise,
                                   const Eigen::Vector3d& ba, const Eigen::Vector3d& bg) {
  Preintegration pre(noise, ba, bg);
  for (std::size_t k = 1; k < samples.size(); ++k) {
    pre.integrate(toSeconds(samples[k].stamp - samples[k - 1].stamp), samples[k - 1].gyro_b,
                  samples[k - 1].accel_b, samples[k].gyro_b, samples[k].accel_b);
  }
  return pre;
}

/// Rotation angle between two orientations, rad.
inline double angleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return so3::log(a.conjugate() * b).norm();
}

}  // namespace vilog::imu::testing
