#pragma once
#include <cmath>

#include "fault_log.h"
#include "vilog/measurements/measurement.h"

namespace vilog::sim {

/// One simulated sensor stream, generated on demand in increasing stamp order.
class StreamGenerator {
 public:
  virtual ~StreamGenerator() = default;
  /// The next measurement of the stream; false at its end.
  virtual bool next(MeasurementData& out) = 0;

  /// What the stream has listed so far beside the data (its faults, a camera's tracks).
  const FaultLog& faults() const { return faults_; }

 protected:
  FaultLog faults_;
};

/// Sensor-clock stamp of tick k of a periodic clock: start + round(k · 1e9 / rate + phase).
inline Timestamp tickStamp(Timestamp start_ns, long long k, double rate_hz, double phase_s = 0.0) {
  return start_ns + static_cast<Timestamp>(std::llround(static_cast<double>(k) * 1e9 / rate_hz + phase_s * 1e9));
}

}  // namespace vilog::sim
