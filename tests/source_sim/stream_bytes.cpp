#include "stream_bytes.h"

#include <cstring>

namespace vilog::sim::test {
namespace {

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

}  // namespace

void appendBytes(const Measurement& m, std::string& out) {
  out += m.sensor;
  out.push_back('\0');
  std::visit(
      [&out](const auto& d) {
        using T = std::decay_t<decltype(d)>;
        put(out, d.stamp);
        if constexpr (std::is_same_v<T, ImuSample>) {
          for (int i = 0; i < 3; ++i) put(out, d.gyro_b[i]);
          for (int i = 0; i < 3; ++i) put(out, d.accel_b[i]);
        } else if constexpr (std::is_same_v<T, FeatureFrame>) {
          put(out, d.width);
          put(out, d.height);
          for (const auto& f : d.features) {
            put(out, f.id);
            put(out, f.uv.x());
            put(out, f.uv.y());
            put(out, f.velocity_px.x());
            put(out, f.velocity_px.y());
          }
        } else if constexpr (std::is_same_v<T, PointCloud>) {
          for (const auto& p : d.points) {
            put(out, p.x);
            put(out, p.y);
            put(out, p.z);
            put(out, p.intensity);
            put(out, p.time_offset_s);
            put(out, p.ring);
          }
        } else if constexpr (std::is_same_v<T, GnssFix>) {
          put(out, d.lat_deg);
          put(out, d.lon_deg);
          put(out, d.h_m);
          for (int i = 0; i < 9; ++i) put(out, d.cov_enu(i));
          put(out, d.status);
        }
      },
      m.data);
}

}  // namespace vilog::sim::test
