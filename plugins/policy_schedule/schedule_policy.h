#pragma once
#include <optional>
#include <string>
#include <vector>

#include "vilog/elastic_policy.h"
#include "vilog/ids.h"
#include "vilog/parameters.h"
#include "vilog/plugin.h"
#include "vilog/time.h"

namespace vilog::policies {

/// Disables modalities over time intervals, whatever their residuals: the paper's loss-and-
/// recovery experiment (e.g. GNSS off from 30 s to 60 s, then back).
///
/// Every factor of a scheduled modality whose stamp (the time of its keyframe) falls in
/// [from, to) of one of its intervals is removed, and its (modality, keyframe) is declared
/// degraded. Times are read in one of two references:
///   - "start" (default): seconds since the origin, the `oldest` stamp of the first window the
///     policy judges after configure() (it is kept for the rest of the run);
///   - "absolute": seconds on the data clock (the IMU clock the stamps are on).
/// Bounds are converted to integer nanoseconds once (rounded to the nearest), so the interval
/// test is exact: a factor at exactly `from_s` is removed, one at exactly `to_s` is kept.
/// Infinite bounds (`.inf`, `-.inf`) are allowed and mean "open-ended".
///
/// IMU (I) and prior (P) factors are never touched: those letters are refused in configure().
/// Output: removed ids sorted ascending without duplicates, degraded pairs sorted by
/// (modality, keyframe).
class SchedulePolicy final : public ElasticPolicy {
 public:
  /// One interval of loss of one modality, in seconds of the time reference.
  struct Interval {
    Modality modality = 0;
    double from_s = 0.0;
    double to_s = 0.0;
  };

  /// How the interval bounds are read.
  enum class TimeReference { kStart, kAbsolute };

  /// intervals (list of {modality, from_s, to_s}), time_reference ("start" or "absolute").
  ParamSchema parameters() const override;
  std::string exampleParameters() const override;

  /// Reads and checks the parameters; an absent key takes its declared default (no intervals,
  /// "start"). Throws ConfigError with the key path, e.g. `policy.intervals[1].to_s` when
  /// from_s >= to_s, `policy.intervals[0].modality` for a modality that is not one letter or is
  /// I or P, `policy.intervals[2].from_s` for a missing bound or NaN. Forgets the origin.
  void configure(const YAML::Node& params, const PluginContext& context) override;

  /// The verdict on one window (see the class comment). Remembers the first window's `oldest`
  /// as the origin of the "start" reference.
  PolicyDecision decide(const std::vector<FactorResidual>& factors,
                        const PolicyWindow& window) override;

  /// The configured intervals, in config order.
  const std::vector<Interval>& intervals() const { return intervals_; }
  TimeReference timeReference() const { return time_reference_; }
  /// The origin of the "start" reference, once a window has been judged.
  const std::optional<Timestamp>& origin() const { return origin_; }

 private:
  // An interval with its bounds in nanoseconds of the reference: [from_ns, to_ns).
  struct Span {
    Modality modality = 0;
    Timestamp from_ns = 0;
    Timestamp to_ns = 0;
  };

  std::vector<Interval> intervals_;
  std::vector<Span> spans_;
  TimeReference time_reference_ = TimeReference::kStart;
  std::optional<Timestamp> origin_;
};

}  // namespace vilog::policies
