#include "chi2_policy.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <utility>

#include <boost/math/distributions/chi_squared.hpp>

#include "vilog/errors.h"

namespace vilog::policies {
namespace {

constexpr const char* kConfidence = "confidence";
constexpr const char* kFrameRejectRatio = "frame_reject_ratio";
constexpr const char* kFrameModalities = "frame_modalities";

std::string joinKey(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

// The shortest text that reads back as the same double ("0.99", not "0.98999999999999999").
std::string formatDouble(double value) {
  char buffer[64];
  auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

std::string formatModalities(const std::string& modalities) {
  std::string text = "[";
  for (std::size_t i = 0; i < modalities.size(); ++i) {
    if (i > 0) text += ", ";
    text += modalities[i];
  }
  return text + "]";
}

bool isAsciiLetter(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }

double readReal(const YAML::Node& params, const char* key, double fallback,
                const std::string& prefix) {
  const YAML::Node node = params[key];
  if (!node.IsDefined()) return fallback;
  if (!node.IsScalar()) throw ConfigError(joinKey(prefix, key), "a number");
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    throw ConfigError(joinKey(prefix, key), "a number, got '" + node.Scalar() + "'");
  }
}

std::string readModalities(const YAML::Node& params, const char* key,
                           const std::string& fallback, const std::string& prefix) {
  const YAML::Node node = params[key];
  if (!node.IsDefined()) return fallback;
  if (!node.IsSequence()) {
    throw ConfigError(joinKey(prefix, key), "a list of one-letter modality names");
  }
  std::string modalities;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node item = node[i];
    const std::string item_path = joinKey(prefix, key) + "[" + std::to_string(i) + "]";
    if (!item.IsScalar() || item.Scalar().size() != 1) {
      throw ConfigError(item_path, "a one-letter modality name (e.g. V, L)");
    }
    modalities.push_back(item.Scalar()[0]);
  }
  return modalities;
}

// Range and consistency checks shared by the constructor and configure(); `prefix` is the key
// path of the policy's node.
void validateOptions(const ChiSquarePolicy::Options& options, const std::string& prefix) {
  if (!(options.confidence > 0.0 && options.confidence < 1.0)) {
    throw ConfigError(joinKey(prefix, kConfidence),
                      "a confidence level strictly between 0 and 1, got " +
                          formatDouble(options.confidence));
  }
  if (!(options.frame_reject_ratio >= 0.0 && options.frame_reject_ratio <= 1.0)) {
    throw ConfigError(joinKey(prefix, kFrameRejectRatio),
                      "a ratio in [0, 1], got " + formatDouble(options.frame_reject_ratio));
  }
  const auto& modalities = options.frame_modalities;
  for (std::size_t i = 0; i < modalities.size(); ++i) {
    const std::string item_path =
        joinKey(prefix, kFrameModalities) + "[" + std::to_string(i) + "]";
    const Modality m = modalities[i];
    if (!isAsciiLetter(m)) {
      throw ConfigError(item_path, "a one-letter modality name (e.g. V, L)");
    }
    if (m == modality::kImu || m == modality::kPrior) {
      throw ConfigError(item_path, std::string("a culled modality; ") + m +
                                       " (IMU or prior) factors are never culled");
    }
    if (modalities.find(m) < i) {
      throw ConfigError(item_path, std::string("each modality once; ") + m + " is listed twice");
    }
  }
}

// Per frame (modality, keyframe, sensor): the factors judged and rejected in this window, and the
// frame's history as the kernel keeps it (N^all and those culled in earlier windows).
struct Group {
  std::vector<FactorId> all;
  std::vector<FactorId> rejected;
  int frame_all = 0;
  int frame_removed = 0;
};

}  // namespace

ChiSquarePolicy::ChiSquarePolicy() = default;

ChiSquarePolicy::ChiSquarePolicy(Options options) : options_(std::move(options)) {
  validateOptions(options_, std::string());
}

ParamSchema ChiSquarePolicy::parameters() const {
  const Options defaults;
  return {
      ParamSpec::real(kConfidence, "chi-square confidence level of the rejection test "
                                   "D > chi2(confidence, dim), strictly between 0 and 1")
          .withDefault(formatDouble(defaults.confidence))
          .range(0.0, 1.0)
          .greaterThan(0.0),
      ParamSpec::real(kFrameRejectRatio,
                      "share of a frame's rejected factors (of one frame modality) above which "
                      "all of them are removed and the modality is degraded in that keyframe")
          .withDefault(formatDouble(defaults.frame_reject_ratio))
          .range(0.0, 1.0),
      ParamSpec::stringList(kFrameModalities,
                            "modality letters judged frame by frame; any other letter but I "
                            "and P is judged factor by factor (like GNSS)")
          .withDefault(formatModalities(defaults.frame_modalities)),
  };
}

std::string ChiSquarePolicy::exampleParameters() const {
  return "{confidence: 0.99, frame_reject_ratio: 0.5, frame_modalities: [V, L]}";
}

void ChiSquarePolicy::configure(const YAML::Node& params, const PluginContext& context) {
  const std::string& prefix = context.config_path;
  if (params.IsDefined() && !params.IsNull() && !params.IsMap()) {
    throw ConfigError(prefix, "a map of the chi2 policy's parameters");
  }
  const Options defaults;
  Options options;
  options.confidence = readReal(params, kConfidence, defaults.confidence, prefix);
  options.frame_reject_ratio =
      readReal(params, kFrameRejectRatio, defaults.frame_reject_ratio, prefix);
  options.frame_modalities =
      readModalities(params, kFrameModalities, defaults.frame_modalities, prefix);
  validateOptions(options, prefix);

  options_ = std::move(options);
  thresholds_.clear();
  log_ = context.log;
  if (log_ != nullptr) {
    log_->info("chi2 policy: confidence " + formatDouble(options_.confidence) +
               ", frame_reject_ratio " + formatDouble(options_.frame_reject_ratio) +
               ", frame_modalities " + formatModalities(options_.frame_modalities));
  }
}

double ChiSquarePolicy::threshold(int dim) {
  if (dim <= 0) {
    throw std::invalid_argument("chi2 policy: no chi-square distribution for dimension " +
                                std::to_string(dim));
  }
  auto it = thresholds_.find(dim);
  if (it == thresholds_.end()) {
    const boost::math::chi_squared distribution(static_cast<double>(dim));
    it = thresholds_.emplace(dim, boost::math::quantile(distribution, options_.confidence)).first;
  }
  return it->second;
}

bool ChiSquarePolicy::isFrameModality(Modality m) const {
  return options_.frame_modalities.find(m) != std::string::npos;
}

PolicyDecision ChiSquarePolicy::decide(const std::vector<FactorResidual>& factors,
                                       const PolicyWindow& /*window*/) {
  // std::map keys: the groups are visited in (modality, keyframe, sensor) order whatever the
  // input order.
  std::map<std::tuple<Modality, KeyframeId, std::string>, Group> groups;
  for (const FactorResidual& f : factors) {
    if (f.modality == modality::kImu || f.modality == modality::kPrior) continue;
    Group& group = groups[{f.modality, f.keyframe, f.sensor}];
    group.all.push_back(f.id);
    group.frame_all = std::max(group.frame_all, f.frame_all);
    group.frame_removed = std::max(group.frame_removed, f.frame_removed);
    const bool rejected = f.dim > 0 && (std::isnan(f.d2) || f.d2 > threshold(f.dim));
    if (rejected) group.rejected.push_back(f.id);
  }

  PolicyDecision decision;
  std::size_t degraded_frames = 0;
  for (const auto& [key, group] : groups) {
    if (group.rejected.empty()) continue;
    // Algorithm 1: the share of the frame's N^all removed so far, this window's rejections
    // included (a frame that lost 40 % in one window and a third of the rest in the next has
    // lost 60 %). Without the kernel's tallies (frame_all 0) the window's factors are N^all.
    const int removed_before = group.frame_removed;
    const int n_all = std::max(group.frame_all,
                               static_cast<int>(group.all.size()) + removed_before);
    const double rejected_share =
        static_cast<double>(removed_before + static_cast<int>(group.rejected.size())) /
        static_cast<double>(n_all);
    const bool degraded = rejected_share > options_.frame_reject_ratio;
    const bool whole_frame = degraded && isFrameModality(std::get<0>(key));
    const std::vector<FactorId>& removed = whole_frame ? group.all : group.rejected;
    decision.remove.insert(decision.remove.end(), removed.begin(), removed.end());
    if (degraded) {
      decision.degraded.push_back({std::get<0>(key), std::get<1>(key), std::get<2>(key)});
      if (whole_frame) ++degraded_frames;
    }
  }
  std::sort(decision.remove.begin(), decision.remove.end());
  decision.remove.erase(std::unique(decision.remove.begin(), decision.remove.end()),
                        decision.remove.end());
  // Already in (modality, keyframe, sensor) order: the groups were visited in that order.

  if (log_ != nullptr && !decision.remove.empty()) {
    log_->debug("chi2 policy: " + std::to_string(decision.remove.size()) + " of " +
                std::to_string(factors.size()) + " factors removed, " +
                std::to_string(decision.degraded.size()) + " degraded pairs (" +
                std::to_string(degraded_frames) + " whole frames)");
  }
  return decision;
}

}  // namespace vilog::policies
