#pragma once
#include <string>
#include <variant>

#include "vilog/measurements/feature_frame.h"
#include "vilog/measurements/gnss_fix.h"
#include "vilog/measurements/image.h"
#include "vilog/measurements/imu_sample.h"
#include "vilog/measurements/point_cloud.h"

namespace vilog {

/// The payload of one measurement.
using MeasurementData = std::variant<ImuSample, FeatureFrame, Image, PointCloud, GnssFix>;

/// One measurement as a source yields it: the name of the sensor it belongs to (a key of the
/// config's `sensors:`) and its payload. Sources yield measurements in non-decreasing stamp order.
struct Measurement {
  std::string sensor;
  MeasurementData data;
};

/// The stamp of any measurement payload.
inline Timestamp stampOf(const MeasurementData& data) {
  return std::visit([](const auto& m) { return m.stamp; }, data);
}

}  // namespace vilog
