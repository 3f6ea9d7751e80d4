#pragma once
#include <cstdint>
#include <string>

#include "vilog/export.h"

namespace vilog {

/// A time stamp or duration in integer nanoseconds. Measurements carry stamps of their own
/// sensor's clock; the kernel maps them onto the IMU clock as t_true = t_stamp + dt_sensor.
using Timestamp = std::int64_t;

/// "No limit": what readyUntil() returns for a sensor with nothing pending.
inline constexpr Timestamp kTimestampMax = INT64_MAX;
/// "Nothing yet": e.g. ImuPropagation::coveredUntil() before the first sample.
inline constexpr Timestamp kTimestampMin = INT64_MIN;

/// Nanoseconds to seconds (solver variables and files are in seconds).
inline double toSeconds(Timestamp t) { return static_cast<double>(t) * 1e-9; }

/// Seconds to nanoseconds, rounded to the nearest nanosecond. Throws std::invalid_argument for a
/// value that is not finite or does not fit in an int64.
VILOG_API Timestamp fromSeconds(double seconds);

/// Seconds with exactly nine decimals, never in exponent notation ("1403715523.912000000").
VILOG_API std::string formatSeconds(Timestamp t);

/// Parses a decimal seconds string ("1403715523.912", "12", "-0.5") into nanoseconds exactly,
/// without going through a double (a double keeps only ~0.2 µs at Unix-epoch magnitudes).
/// Throws std::invalid_argument naming the text when it is not a number.
VILOG_API Timestamp parseSeconds(const std::string& text);

}  // namespace vilog
