#pragma once
#include <array>
#include <cstddef>

#include "vilog/time.h"

namespace vilog::kernel {

/// A sensor's measurement period as its stamps show it: the median spacing of the last
/// kIntervals distinct stamps handed to it (robust to a dropped message or a burst). Feeds the
/// default expected gap of the active topology (DESIGN.md, graph manager: 1.5 × the period).
class MeasurementPeriod {
 public:
  static constexpr std::size_t kIntervals = 31;

  /// One measurement's stamp. A stamp equal to the previous one (several messages of one
  /// instant) or earlier (the plugin drops it) adds no interval.
  void add(Timestamp stamp);

  /// The median of the recent intervals; 0 before two distinct stamps were seen.
  Timestamp median() const;

 private:
  std::array<Timestamp, kIntervals> intervals_{};
  std::size_t count_ = 0;  // intervals recorded so far (the ring holds min(count_, kIntervals))
  Timestamp last_ = 0;
  bool any_ = false;
};

}  // namespace vilog::kernel
