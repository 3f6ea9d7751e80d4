#include "pipeline/stamp_shift.h"

#include <algorithm>
#include <utility>
#include <variant>

namespace vilog::kernel {

StampShifter::StampShifter(std::map<std::string, Timestamp> shifts_ns) {
  for (const auto& [sensor, shift] : shifts_ns) {
    if (shift == 0) continue;
    shifts_.emplace(sensor, shift);
    min_shift_ = std::min(min_shift_, shift);
  }
}

void StampShifter::push(Measurement measurement) {
  const Timestamp source_stamp = stampOf(measurement.data);
  newest_source_stamp_ = any_input_ ? std::max(newest_source_stamp_, source_stamp) : source_stamp;
  any_input_ = true;
  const auto it = shifts_.find(measurement.sensor);
  if (it != shifts_.end()) {
    std::visit([shift = it->second](auto& m) { m.stamp += shift; }, measurement.data);
  }
  const Timestamp stamp = stampOf(measurement.data);
  std::size_t slot;
  if (!free_slots_.empty()) {
    slot = free_slots_.back();
    free_slots_.pop_back();
    slots_[slot] = std::move(measurement);
  } else {
    slot = slots_.size();
    slots_.push_back(std::move(measurement));
  }
  queue_.push(Held{stamp, next_order_++, slot});
}

bool StampShifter::pop(Measurement& out) {
  if (queue_.empty()) return false;
  const Held& top = queue_.top();
  // A measurement still to come has a shifted stamp >= newest_source_stamp_ + min_shift_; at
  // equal stamps the held one came first from the source, so it goes first.
  if (!finished_ && top.stamp > newest_source_stamp_ + min_shift_) return false;
  out = std::move(slots_[top.slot]);
  free_slots_.push_back(top.slot);
  queue_.pop();
  return true;
}

}  // namespace vilog::kernel
