#pragma once
// Bad input the sensor checks hand a plugin under test (DESIGN.md, "Conformance kit": NaN/Inf,
// empty and out-of-order input give no factor or a clear error, never a NaN residual or a crash).
#include <optional>

#include "vilog/measurements/measurement.h"

namespace vilog::conformance {

/// One kind of bad input.
///   kNan, kInf     a copy of a measurement with its first value NaN / +Inf (IMU: gyro x; GNSS:
///                  latitude; point cloud: the first point's x; feature frame: the first
///                  feature's u), at the measurement's own stamp, handed over before it;
///   kEmpty         a copy with nothing in it (a cloud without points, a frame without features,
///                  an image of 0 × 0), handed over before it;
///   kOutOfOrder    the sensor's previous measurement once more, handed over after the current
///                  one: its stamp goes back.
enum class InputFault { kNan, kInf, kEmpty, kOutOfOrder };

inline constexpr InputFault kInputFaults[] = {InputFault::kNan, InputFault::kInf,
                                               InputFault::kEmpty, InputFault::kOutOfOrder};

/// "nan", "inf", "empty", "out_of_order": the check's suffix (sensor.bad_input.<name>).
const char* inputFaultName(InputFault fault);

/// The bad copy of `measurement` for kNan, kInf and kEmpty; nothing for kOutOfOrder (the caller
/// re-sends the previous measurement), or when the kind has no meaning for the payload (an empty
/// IMU sample or GNSS fix, a NaN pixel of an image; a NaN point of a cloud without points).
std::optional<MeasurementData> badCopy(InputFault fault, const MeasurementData& measurement);

}  // namespace vilog::conformance
