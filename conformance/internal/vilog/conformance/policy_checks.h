#pragma once
#include <cstdint>
#include <functional>
#include <memory>

#include "vilog/conformance/report.h"
#include "vilog/elastic_policy.h"

namespace vilog::conformance {

/// Makes a fresh policy instance, configured (the kit calls it several times: every instance
/// must start in the same state).
using PolicyFactory = std::function<std::shared_ptr<ElasticPolicy>()>;

/// What the policy checks feed: `windows` generated windows from `seed`.
struct PolicyCheckOptions {
  std::uint64_t seed = 1;
  int windows = 12;
};

/// The policy checks, on generated windows (generateFactorWindows):
///   policy.decides              decide() returns on every window without throwing;
///   policy.deterministic        the same window twice on one instance, and the same sequence
///                               on two instances, give identical decisions;
///   policy.order_independent    the windows with their factors shuffled give the same
///                               decisions as sets (removed ids, degraded pairs);
///   policy.keeps_imu_and_prior  no decision removes an I or P factor;
///   policy.removes_existing     every removed id is a factor of the window;
///   policy.degraded_pairs_exist every degraded pair is a frame of the window: (modality,
///                               keyframe, sensor), or (modality, keyframe) when it names no
///                               sensor;
///   policy.non_finite_residuals with NaN / ±Inf D values: no exception, no I or P removal,
///                               only existing ids, only existing pairs;
///   policy.empty_window         an empty window: no exception, nothing removed or degraded.
void checkPolicy(const PolicyFactory& factory, const PolicyCheckOptions& options, Report& report);

}  // namespace vilog::conformance
