#pragma once
#include <map>
#include <string>
#include <vector>

#include "vilog/elastic_policy.h"
#include "vilog/ids.h"
#include "vilog/logger.h"
#include "vilog/parameters.h"
#include "vilog/plugin.h"

namespace vilog::policies {

/// The residual-consistency policy of the paper (Algorithm 1, line 5 onwards): a factor is
/// rejected when its squared whitened residual D = ‖e‖² exceeds the χ² quantile of its
/// residual dimension at the configured confidence, D > χ²(confidence, dim).
///
/// Modalities are judged in one of two ways:
///   - frame modalities (`frame_modalities`, default V and L): per frame (one sensor's factors
///     of the modality on one keyframe). Each rejected factor is removed; when strictly more than
///     `frame_reject_ratio` of the frame's N^all were removed (those culled in earlier windows
///     plus this window's rejections, over N^all: (removed + rejected) / N^all > ratio, so
///     exactly 50 % is kept at the default 0.5), every remaining factor of the frame is removed
///     and the frame is declared degraded.
///   - every other modality letter except I and P (GNSS and plugin-defined letters): factor by
///     factor; each rejected factor is removed. The pair (modality, keyframe) is declared
///     degraded when more than `frame_reject_ratio` of that keyframe's factors of the modality
///     were rejected, with the same strict comparison — with the usual single GNSS fix per
///     keyframe, a rejected fix degrades GNSS at that keyframe. The surviving factors of the
///     keyframe stay, unlike for a frame modality.
///   - IMU (I) and prior (P) factors are never judged, never removed, never counted.
///
/// N^all and the earlier removals come with each factor (FactorResidual::frame_all,
/// frame_removed: the kernel keeps them, so the policy stays stateless); when they are absent
/// (0) the factors given are the frame's N^all. A D that is NaN is treated as rejected (an
/// evaluation that produced no usable residual is not consistent); +Inf exceeds every threshold.
/// A factor with dim <= 0 has no χ² distribution and is never rejected (it is still counted).
///
/// The output is deterministic whatever the input order: removed ids sorted ascending without
/// duplicates, degraded pairs sorted by (modality, keyframe, sensor).
class ChiSquarePolicy final : public ElasticPolicy {
 public:
  /// The effective configuration, with the defaults the parameters declare.
  struct Options {
    /// χ² confidence level, strictly inside (0, 1).
    double confidence = 0.99;
    /// Share of rejected factors above which a frame's factors all go, in [0, 1].
    double frame_reject_ratio = 0.5;
    /// The modality letters judged frame by frame, one character each ("VL").
    std::string frame_modalities = "VL";
  };

  /// Starts with the default options (as if configured with "{}").
  ChiSquarePolicy();
  /// Starts with the given options; throws ConfigError (key path without prefix) when invalid.
  explicit ChiSquarePolicy(Options options);

  /// confidence, frame_reject_ratio, frame_modalities.
  ParamSchema parameters() const override;
  std::string exampleParameters() const override;

  /// Reads the validated parameters. A key that is absent takes its declared default, so a
  /// node that did not go through validateParameters() works too. Throws ConfigError naming
  /// `<context.config_path>.<key>` for a wrong type or a value out of range (confidence not
  /// strictly between 0 and 1, ratio outside [0, 1], a frame modality that is not one letter,
  /// is I or P, or is listed twice).
  void configure(const YAML::Node& params, const PluginContext& context) override;

  /// The verdict on one window (see the class comment). `window` is not used.
  PolicyDecision decide(const std::vector<FactorResidual>& factors,
                        const PolicyWindow& window) override;

  /// The rejection threshold χ²(confidence, dim) for a residual of dimension `dim` > 0 (Boost.Math
  /// quantile, cached per dimension until the next configure()). Throws std::invalid_argument
  /// for dim <= 0.
  double threshold(int dim);

  /// The effective options.
  const Options& options() const { return options_; }

 private:
  bool isFrameModality(Modality m) const;

  Options options_;
  std::map<int, double> thresholds_;  // dim -> χ² quantile at options_.confidence
  const Logger* log_ = nullptr;
};

}  // namespace vilog::policies
