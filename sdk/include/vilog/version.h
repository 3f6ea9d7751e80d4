#pragma once
#include <cstdint>

namespace vilog {

/// SDK release, as printed by `vilog plugins` and recorded in every plugin's ABI record.
inline constexpr const char* kSdkVersion = "0.2.0";

/// Plugin ABI version. The loader refuses a plugin built against a different major, or a newer
/// minor than the kernel's: a minor bump only adds (new virtual functions at the end of an
/// interface are not allowed; new interfaces and new free functions are).
///
/// ABI 2 (SDK 0.2): SensorPlugin::expectedGap/onWorldTransform, GraphAccess::isDegraded and the
/// world frame (worldFrame, declareWorldEnu, transformWorld with the ENU origin), the sensor and
/// frame tallies in FactorResidual and DegradedPair, ImuPropagation::coveredUntil/navStatesAt,
/// the DepthProvider's keyframe-frame query with its DepthEstimate.
inline constexpr std::uint32_t kAbiMajor = 2;
inline constexpr std::uint32_t kAbiMinor = 0;

}  // namespace vilog
