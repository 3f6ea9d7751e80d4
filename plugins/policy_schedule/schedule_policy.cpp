#include "schedule_policy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "vilog/errors.h"

namespace vilog::policies {
namespace {

constexpr const char* kIntervals = "intervals";
constexpr const char* kTimeReference = "time_reference";
constexpr const char* kModality = "modality";
constexpr const char* kFromS = "from_s";
constexpr const char* kToS = "to_s";
constexpr const char* kStart = "start";
constexpr const char* kAbsolute = "absolute";

constexpr Timestamp kMinTime = std::numeric_limits<Timestamp>::min();
constexpr Timestamp kMaxTime = std::numeric_limits<Timestamp>::max();

std::string joinKey(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

// a + b without overflow: saturates at the int64 limits (the open-ended bounds).
Timestamp saturatingAdd(Timestamp a, Timestamp b) {
  if (b > 0 && a > kMaxTime - b) return kMaxTime;
  if (b < 0 && a < kMinTime - b) return kMinTime;
  return a + b;
}

// A bound in seconds, read from its YAML text: exactly to the nanosecond when written as a
// decimal (parseSeconds, no double rounding at data-clock magnitudes), otherwise through a
// double; ±infinity and values beyond the int64 range saturate. Returns {seconds, nanoseconds}.
std::pair<double, Timestamp> readBound(const YAML::Node& interval, const char* key,
                                       const std::string& path) {
  const YAML::Node node = interval[key];
  const std::string key_path = joinKey(path, key);
  if (!node.IsDefined() || node.IsNull()) {
    throw ConfigError(key_path, "a time in seconds (required)");
  }
  if (!node.IsScalar()) throw ConfigError(key_path, "a time in seconds");
  double seconds = 0.0;
  try {
    seconds = node.as<double>();
  } catch (const YAML::Exception&) {
    throw ConfigError(key_path, "a time in seconds, got '" + node.Scalar() + "'");
  }
  if (std::isnan(seconds)) throw ConfigError(key_path, "a time in seconds, got NaN");
  if (std::isinf(seconds)) return {seconds, seconds > 0 ? kMaxTime : kMinTime};
  try {
    return {seconds, parseSeconds(node.Scalar())};
  } catch (const std::invalid_argument&) {
    // Not a plain decimal (or out of the int64 range): the double is all there is.
  }
  if (seconds >= 9.2e9) return {seconds, kMaxTime};
  if (seconds <= -9.2e9) return {seconds, kMinTime};
  return {seconds, fromSeconds(seconds)};
}

bool isAsciiLetter(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }

Modality readModality(const YAML::Node& interval, const std::string& path) {
  const YAML::Node node = interval[kModality];
  const std::string key_path = joinKey(path, kModality);
  if (!node.IsDefined() || node.IsNull()) {
    throw ConfigError(key_path, "a one-letter modality name, e.g. G (required)");
  }
  if (!node.IsScalar() || node.Scalar().size() != 1 || !isAsciiLetter(node.Scalar()[0])) {
    throw ConfigError(key_path, "a one-letter modality name, e.g. G");
  }
  const Modality m = node.Scalar()[0];
  if (m == modality::kImu || m == modality::kPrior) {
    throw ConfigError(key_path, std::string("a modality that may be disabled; ") + m +
                                    " (IMU or prior) factors are never culled");
  }
  return m;
}

}  // namespace

ParamSchema SchedulePolicy::parameters() const {
  return {
      ParamSpec::list(kIntervals,
                      "the intervals [from_s, to_s) over which a modality's factors are removed",
                      ParamSpec::map("interval", "one modality disabled over one interval",
                                     {ParamSpec::string(kModality,
                                                        "the modality letter (not I or P)")
                                          .required(),
                                      ParamSpec::real(kFromS, "start of the interval (included)")
                                          .required()
                                          .unit("s"),
                                      ParamSpec::real(kToS, "end of the interval (excluded)")
                                          .required()
                                          .unit("s")}))
          .withDefault("[]"),
      ParamSpec::string(kTimeReference,
                        "start: seconds since the first window's oldest stamp; absolute: "
                        "seconds on the data clock")
          .withDefault(kStart)
          .oneOf({kStart, kAbsolute}),
  };
}

std::string SchedulePolicy::exampleParameters() const {
  return "{time_reference: start, intervals: [{modality: G, from_s: 30.0, to_s: 60.0}]}";
}

void SchedulePolicy::configure(const YAML::Node& params, const PluginContext& context) {
  const std::string& prefix = context.config_path;
  if (params.IsDefined() && !params.IsNull() && !params.IsMap()) {
    throw ConfigError(prefix, "a map of the schedule policy's parameters");
  }

  TimeReference reference = TimeReference::kStart;
  const YAML::Node reference_node = params[kTimeReference];
  if (reference_node.IsDefined()) {
    const std::string text = reference_node.IsScalar() ? reference_node.Scalar() : std::string();
    if (text == kAbsolute) {
      reference = TimeReference::kAbsolute;
    } else if (text != kStart) {
      throw ConfigError(joinKey(prefix, kTimeReference), "one of: start, absolute");
    }
  }

  std::vector<Interval> intervals;
  std::vector<Span> spans;
  const YAML::Node list = params[kIntervals];
  if (list.IsDefined() && !list.IsNull()) {
    if (!list.IsSequence()) {
      throw ConfigError(joinKey(prefix, kIntervals),
                        "a list of {modality, from_s, to_s} maps");
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node item = list[i];
      const std::string path = joinKey(prefix, kIntervals) + "[" + std::to_string(i) + "]";
      if (!item.IsMap()) throw ConfigError(path, "a map {modality, from_s, to_s}");
      Interval interval;
      Span span;
      interval.modality = span.modality = readModality(item, path);
      std::tie(interval.from_s, span.from_ns) = readBound(item, kFromS, path);
      std::tie(interval.to_s, span.to_ns) = readBound(item, kToS, path);
      if (!(span.from_ns < span.to_ns)) {
        throw ConfigError(joinKey(path, kToS),
                          "a time greater than from_s (" + item[kFromS].Scalar() + " s), got " +
                              item[kToS].Scalar() + " s");
      }
      intervals.push_back(interval);
      spans.push_back(span);
    }
  }

  intervals_ = std::move(intervals);
  spans_ = std::move(spans);
  time_reference_ = reference;
  origin_.reset();
  if (context.log != nullptr) {
    context.log->info("schedule policy: " + std::to_string(intervals_.size()) +
                      " interval(s), time reference " +
                      (reference == TimeReference::kStart ? kStart : kAbsolute));
  }
}

PolicyDecision SchedulePolicy::decide(const std::vector<FactorResidual>& factors,
                                      const PolicyWindow& window) {
  if (!origin_) origin_ = window.oldest;
  const Timestamp base = time_reference_ == TimeReference::kStart ? *origin_ : 0;

  // The spans in absolute time; saturated bounds stay open-ended.
  std::vector<Span> absolute = spans_;
  for (Span& span : absolute) {
    span.from_ns = span.from_ns == kMinTime ? kMinTime : saturatingAdd(base, span.from_ns);
    span.to_ns = span.to_ns == kMaxTime ? kMaxTime : saturatingAdd(base, span.to_ns);
  }

  PolicyDecision decision;
  std::set<DegradedPair> degraded;  // ordered: deterministic output
  for (const FactorResidual& f : factors) {
    if (f.modality == modality::kImu || f.modality == modality::kPrior) continue;
    const bool disabled = std::any_of(absolute.begin(), absolute.end(), [&f](const Span& s) {
      return s.modality == f.modality && s.from_ns <= f.stamp && f.stamp < s.to_ns;
    });
    if (!disabled) continue;
    decision.remove.push_back(f.id);
    degraded.insert(DegradedPair{f.modality, f.keyframe, f.sensor});
  }
  std::sort(decision.remove.begin(), decision.remove.end());
  decision.remove.erase(std::unique(decision.remove.begin(), decision.remove.end()),
                        decision.remove.end());
  decision.degraded.assign(degraded.begin(), degraded.end());
  return decision;
}

}  // namespace vilog::policies
