#pragma once
#include <cstdint>
#include <map>
#include <queue>
#include <string>
#include <vector>

#include "vilog/measurements/measurement.h"

namespace vilog::kernel {

/// The stage between the source and the sensors that applies `sensors.<name>.stamp_shift_s`:
/// every measurement of a shifted sensor gets `shift` added to its stamp (a point cloud's
/// per-point times are relative to its stamp, so they move with it), and the merged stream stays
/// in non-decreasing stamp order, ties in source order.
///
/// Ordering: the source yields non-decreasing stamps, so once it has yielded stamp t no later
/// measurement can come out before t + min(0, shifts): everything buffered up to there goes.
/// What waits is at most (max shift − min shift) of data, ≤ 2 s with |shift| ≤ 1 s.
class StampShifter {
 public:
  /// `shifts_ns`: sensor name → shift (ns); sensors not named are not shifted.
  explicit StampShifter(std::map<std::string, Timestamp> shifts_ns);

  /// Whether any sensor is shifted (when none is, a run skips the stage).
  bool active() const { return !shifts_.empty(); }

  /// The next measurement as the source yielded it.
  void push(Measurement measurement);
  /// The source has no more data: what is buffered may all go.
  void finish() { finished_ = true; }
  /// The next measurement in shifted order, if it can no longer be overtaken (or the source
  /// has finished); false when the stage needs more input (or is empty after finish()).
  bool pop(Measurement& out);

  /// Measurements held back, for tests.
  std::size_t buffered() const { return queue_.size(); }

 private:
  struct Held {
    Timestamp stamp;
    std::uint64_t order;
    std::size_t slot;
  };
  struct Later {
    bool operator()(const Held& a, const Held& b) const {
      return a.stamp != b.stamp ? a.stamp > b.stamp : a.order > b.order;
    }
  };

  std::map<std::string, Timestamp> shifts_;
  Timestamp min_shift_ = 0;  // min(0, shifts)
  bool any_input_ = false;
  bool finished_ = false;
  Timestamp newest_source_stamp_ = 0;
  std::uint64_t next_order_ = 0;
  std::priority_queue<Held, std::vector<Held>, Later> queue_;
  std::vector<Measurement> slots_;
  std::vector<std::size_t> free_slots_;
};

}  // namespace vilog::kernel
