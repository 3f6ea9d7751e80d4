#include "vilog/conformance/stream_digest.h"

#include <cmath>
#include <cstring>
#include <type_traits>

namespace vilog::conformance {
namespace {

std::string indexed(const std::string& name, std::size_t i) {
  return name + "[" + std::to_string(i) + "]";
}

template <class Vector>
std::optional<std::string> firstNonFinite(const Vector& v, const std::string& name) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) return indexed(name, static_cast<std::size_t>(i));
  }
  return std::nullopt;
}

}  // namespace

void StreamDigest::bytes(const void* data, std::size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    hash_ ^= p[i];
    hash_ *= 0x100000001b3ull;
  }
}

void StreamDigest::text(const std::string& s) {
  pod(static_cast<std::uint64_t>(s.size()));
  bytes(s.data(), s.size());
}

void StreamDigest::add(const Measurement& measurement) {
  ++count_;
  text(measurement.sensor);
  pod(static_cast<std::uint64_t>(measurement.data.index()));
  std::visit(
      [this](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        pod(m.stamp);
        if constexpr (std::is_same_v<T, ImuSample>) {
          for (int i = 0; i < 3; ++i) pod(m.gyro_b[i]);
          for (int i = 0; i < 3; ++i) pod(m.accel_b[i]);
        } else if constexpr (std::is_same_v<T, FeatureFrame>) {
          pod(m.width);
          pod(m.height);
          pod(static_cast<std::uint64_t>(m.features.size()));
          for (const Feature& f : m.features) {
            pod(f.id);
            pod(f.uv[0]);
            pod(f.uv[1]);
            pod(f.velocity_px[0]);
            pod(f.velocity_px[1]);
          }
        } else if constexpr (std::is_same_v<T, Image>) {
          pod(m.width);
          pod(m.height);
          pod(m.channels);
          pod(m.step);
          pod(static_cast<std::uint64_t>(m.data.size()));
          bytes(m.data.data(), m.data.size());
        } else if constexpr (std::is_same_v<T, PointCloud>) {
          pod(static_cast<std::uint64_t>(m.points.size()));
          for (const LidarPoint& p : m.points) {
            pod(p.x);
            pod(p.y);
            pod(p.z);
            pod(p.intensity);
            pod(p.time_offset_s);
            pod(p.ring);
          }
        } else if constexpr (std::is_same_v<T, GnssFix>) {
          pod(m.lat_deg);
          pod(m.lon_deg);
          pod(m.h_m);
          for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) pod(m.cov_enu(r, c));
          }
          pod(m.status);
        }
      },
      measurement.data);
}

void StreamDigest::add(const GroundTruthPose& pose) {
  ++count_;
  pod(pose.stamp);
  for (int i = 0; i < 3; ++i) pod(pose.T_w_b.p[i]);
  for (int i = 0; i < 4; ++i) pod(pose.T_w_b.q.coeffs()[i]);
}

std::optional<std::string> nonFiniteField(const MeasurementData& measurement) {
  return std::visit(
      [](const auto& m) -> std::optional<std::string> {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, ImuSample>) {
          if (auto f = firstNonFinite(m.gyro_b, "gyro_b")) return f;
          return firstNonFinite(m.accel_b, "accel_b");
        } else if constexpr (std::is_same_v<T, FeatureFrame>) {
          for (std::size_t i = 0; i < m.features.size(); ++i) {
            const std::string name = indexed("features", i);
            if (auto f = firstNonFinite(m.features[i].uv, name + ".uv")) return f;
            if (auto f = firstNonFinite(m.features[i].velocity_px, name + ".velocity_px")) return f;
          }
          return std::nullopt;
        } else if constexpr (std::is_same_v<T, Image>) {
          return std::nullopt;
        } else if constexpr (std::is_same_v<T, PointCloud>) {
          for (std::size_t i = 0; i < m.points.size(); ++i) {
            const LidarPoint& p = m.points[i];
            const std::string name = indexed("points", i);
            if (!std::isfinite(p.x)) return name + ".x";
            if (!std::isfinite(p.y)) return name + ".y";
            if (!std::isfinite(p.z)) return name + ".z";
            if (!std::isfinite(p.intensity)) return name + ".intensity";
            if (!std::isfinite(p.time_offset_s)) return name + ".time_offset_s";
          }
          return std::nullopt;
        } else {
          if (!std::isfinite(m.lat_deg)) return std::string("lat_deg");
          if (!std::isfinite(m.lon_deg)) return std::string("lon_deg");
          if (!std::isfinite(m.h_m)) return std::string("h_m");
          for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) {
              if (!std::isfinite(m.cov_enu(r, c))) {
                return "cov_enu(" + std::to_string(r) + "," + std::to_string(c) + ")";
              }
            }
          }
          return std::nullopt;
        }
      },
      measurement);
}

std::optional<std::string> nonFiniteField(const GroundTruthPose& pose) {
  if (auto f = firstNonFinite(pose.T_w_b.p, "T_w_b.p")) return f;
  return firstNonFinite(pose.T_w_b.q.coeffs(), "T_w_b.q");
}

const char* payloadName(const MeasurementData& measurement) {
  switch (measurement.index()) {
    case 0: return "imu";
    case 1: return "feature frame";
    case 2: return "image";
    case 3: return "point cloud";
    case 4: return "gnss fix";
  }
  return "measurement";
}

}  // namespace vilog::conformance
