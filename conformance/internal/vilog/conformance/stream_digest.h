#pragma once
#include <cstdint>
#include <optional>
#include <string>

#include "vilog/measurements/ground_truth.h"
#include "vilog/measurements/measurement.h"

namespace vilog::conformance {

/// A 64-bit FNV-1a hash of a measurement stream, over every field's bytes (doubles and floats
/// by their bit patterns, so -0.0 and 0.0 differ and nothing is rounded): two streams with the
/// same digest are, for all practical purposes, bit-identical.
class StreamDigest {
 public:
  void add(const Measurement& measurement);
  void add(const GroundTruthPose& pose);
  std::uint64_t value() const { return hash_; }
  /// How many measurements and poses went in.
  std::uint64_t count() const { return count_; }

 private:
  void bytes(const void* data, std::size_t size);
  template <class T>
  void pod(const T& value) { bytes(&value, sizeof(T)); }
  void text(const std::string& s);

  std::uint64_t hash_ = 0xcbf29ce484222325ull;
  std::uint64_t count_ = 0;
};

/// The first numeric field of `measurement` that is NaN or infinite, named
/// ("accel_b[2]", "features[3].uv[0]", "points[17].time_offset_s", "cov_enu(1,1)"), or nothing.
std::optional<std::string> nonFiniteField(const MeasurementData& measurement);

/// The same for a ground-truth pose ("T_w_b.p[0]", "T_w_b.q[3]").
std::optional<std::string> nonFiniteField(const GroundTruthPose& pose);

/// "imu", "feature frame", "image", "point cloud", "gnss fix".
const char* payloadName(const MeasurementData& measurement);

}  // namespace vilog::conformance
