#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "vilog/factor.h"
#include "vilog/ids.h"

namespace ceres::internal {
class ResidualBlock;
}  // namespace ceres::internal

namespace vilog::kernel {

/// Why a factor left the graph.
enum class FactorExit { kCulled, kRetired, kMarginalized, kDropped };

/// One active factor of the window: the plugin's factor, who added it ("kernel" for the
/// marginalisation prior) and its residual block in the window's ceres::Problem.
struct FactorEntry {
  FactorId id = 0;
  std::shared_ptr<const Factor> factor;
  std::string owner;
  ceres::internal::ResidualBlock* residual_block = nullptr;
};

/// One frame's tally (a frame: one sensor's judged factors on one keyframe — IMU factors and
/// priors are never judged and not counted): its active factors and those culled so far. N^all = active + culled (a factor its plugin retired, e.g. replaced by a
/// re-association, no longer counts; its replacement does).
struct FrameTally {
  int active = 0;
  int culled = 0;
  int all() const { return active + culled; }
};

/// The window's active factors by id (ids from 1, in order of addition, never reused), and the
/// memory of culled factors so that culling stays sticky: a factor object the policy removed is
/// refused if its plugin offers it again (until its keyframe leaves the window).
class FactorSet {
 public:
  /// A new id for `factor`, active.
  FactorId add(std::shared_ptr<const Factor> factor, std::string owner,
               ceres::internal::ResidualBlock* residual_block);
  /// A new id that is never active (for a re-offered culled factor).
  FactorId reserveInactive() { return next_id_++; }
  /// Takes an active factor out (the caller removed its residual block from the problem).
  /// Returns the entry that was removed.
  FactorEntry remove(FactorId id, FactorExit why);

  bool isActive(FactorId id) const { return active_.count(id) != 0; }
  const FactorEntry* find(FactorId id) const;
  /// The active factors, in id order.
  const std::map<FactorId, FactorEntry>& active() const { return active_; }

  /// Whether this very factor object was culled (sticky culling).
  bool wasCulled(const Factor* factor) const;
  /// Forgets culled factors and frame tallies whose keyframe is `keyframe` or older (it left
  /// the window).
  void forgetCulledUpTo(KeyframeId keyframe);

  /// The tally of `owner`'s frame on `keyframe` (zeros when it has none). Factors on no
  /// keyframe (kNoKeyframe) belong to no frame.
  FrameTally frame(const std::string& owner, KeyframeId keyframe) const;

 private:
  std::map<FactorId, FactorEntry> active_;
  std::multimap<KeyframeId, std::shared_ptr<const Factor>> culled_;
  std::map<std::pair<KeyframeId, std::string>, FrameTally> frames_;  // keyframe first: pruned in order
  FactorId next_id_ = 1;
};

}  // namespace vilog::kernel
