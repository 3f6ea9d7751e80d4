#include "graph/measurement_period.h"

#include <algorithm>

namespace vilog::kernel {

void MeasurementPeriod::add(Timestamp stamp) {
  if (any_ && stamp > last_) {
    intervals_[count_ % kIntervals] = stamp - last_;
    ++count_;
  }
  if (!any_ || stamp > last_) last_ = stamp;
  any_ = true;
}

Timestamp MeasurementPeriod::median() const {
  const std::size_t n = std::min(count_, kIntervals);
  if (n == 0) return 0;
  std::array<Timestamp, kIntervals> sorted = intervals_;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.begin() + n);
  return sorted[n / 2];
}

}  // namespace vilog::kernel
