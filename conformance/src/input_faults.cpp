#include "input_faults.h"

#include <limits>
#include <type_traits>

namespace vilog::conformance {

const char* inputFaultName(InputFault fault) {
  switch (fault) {
    case InputFault::kNan:
      return "nan";
    case InputFault::kInf:
      return "inf";
    case InputFault::kEmpty:
      return "empty";
    case InputFault::kOutOfOrder:
      return "out_of_order";
  }
  return "?";
}

namespace {

// The payload with its first value set to `value`, or nothing when it has none to set.
std::optional<MeasurementData> withFirstValue(const MeasurementData& measurement, double value) {
  return std::visit(
      [value](const auto& m) -> std::optional<MeasurementData> {
        using T = std::decay_t<decltype(m)>;
        T copy = m;
        if constexpr (std::is_same_v<T, ImuSample>) {
          copy.gyro_b.x() = value;
        } else if constexpr (std::is_same_v<T, GnssFix>) {
          copy.lat_deg = value;
        } else if constexpr (std::is_same_v<T, PointCloud>) {
          if (copy.points.empty()) return std::nullopt;
          copy.points.front().x = static_cast<float>(value);
        } else if constexpr (std::is_same_v<T, FeatureFrame>) {
          if (copy.features.empty()) return std::nullopt;
          copy.features.front().uv.x() = value;
        } else {
          return std::nullopt;  // an image's pixels are bytes: nothing can be NaN
        }
        return MeasurementData(std::move(copy));
      },
      measurement);
}

std::optional<MeasurementData> emptied(const MeasurementData& measurement) {
  return std::visit(
      [](const auto& m) -> std::optional<MeasurementData> {
        using T = std::decay_t<decltype(m)>;
        T copy = m;
        if constexpr (std::is_same_v<T, PointCloud>) {
          copy.points.clear();
        } else if constexpr (std::is_same_v<T, FeatureFrame>) {
          copy.features.clear();
        } else if constexpr (std::is_same_v<T, Image>) {
          copy.width = 0;
          copy.height = 0;
          copy.step = 0;
          copy.data.clear();
        } else {
          return std::nullopt;  // an IMU sample or a GNSS fix is never empty
        }
        return MeasurementData(std::move(copy));
      },
      measurement);
}

}  // namespace

std::optional<MeasurementData> badCopy(InputFault fault, const MeasurementData& measurement) {
  switch (fault) {
    case InputFault::kNan:
      return withFirstValue(measurement, std::numeric_limits<double>::quiet_NaN());
    case InputFault::kInf:
      return withFirstValue(measurement, std::numeric_limits<double>::infinity());
    case InputFault::kEmpty:
      return emptied(measurement);
    case InputFault::kOutOfOrder:
      return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace vilog::conformance
