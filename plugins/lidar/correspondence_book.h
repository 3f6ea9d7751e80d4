#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>

#include "vilog/ids.h"

namespace vilog::lidar {

/// One point-to-plane correspondence's identity: point `point` of keyframe i's plane points
/// against keyframe j's plane (j ∈ {i−1, i−2}). The factor belongs to frame i.
struct CorrespondenceKey {
  KeyframeId i = kNoKeyframe;
  std::uint32_t point = 0;
  KeyframeId j = kNoKeyframe;

  bool operator<(const CorrespondenceKey& o) const {
    if (i != o.i) return i < o.i;
    if (j != o.j) return j < o.j;
    return point < o.point;
  }
  bool operator==(const CorrespondenceKey& o) const {
    return i == o.i && point == o.point && j == o.j;
  }
};

/// The LiDAR plugin's memory of its correspondences across windows (issue 11). Correspondences
/// stay fixed through both LM stages of a window and are re-associated in the next one, keyed
/// by (keyframe i, point, keyframe j):
///   - a key whose factor the policy culled is never associated again (culling is sticky: a
///     re-association would otherwise bring the factor back under a new object);
///   - re-associating a live key replaces its factor: the plugin retires the old one and adds
///     the new one, so the frame's N^all (active + culled, as the kernel counts it: a retired
///     factor no longer counts, its replacement does) does not grow with re-association, and
///     the > 50 % frame rule can fire;
///   - a pair (i, j) gets at most `max_per_pair` keys over its life, culled ones included, so
///     culled keys are not refilled with fresh points either.
/// Use per window: sync() with the graph (which factors are still active), then for each
/// association offer(key); when allowed, add the factor to the batch, retire offer's `retire`
/// (if any) and commit(key, new id). forgetUpTo() when a keyframe leaves the window.
class CorrespondenceBook {
 public:
  /// `max_per_pair` >= 1 (N of issue 11); throws std::invalid_argument otherwise.
  explicit CorrespondenceBook(int max_per_pair);

  /// What offer() allows.
  ///   kNew       a key not seen before, with room in its pair.
  ///   kReplace   a live key: its factor `retire` gives way to the new one.
  ///   kCulled    refused: the key's factor was culled.
  ///   kPending   refused: the key was committed in this window already (one factor a key).
  ///   kPairFull  refused: the pair (i, j) has its max_per_pair keys.
  enum class Decision { kNew, kReplace, kCulled, kPending, kPairFull };
  struct Offer {
    Decision decision = Decision::kNew;
    std::optional<FactorId> retire;
    bool allowed() const { return decision == Decision::kNew || decision == Decision::kReplace; }
  };

  /// Learns which committed factors the graph no longer has: those were culled (this plugin
  /// retires only through offer/commit, and forgets marginalised keyframes first), and stay
  /// culled. Starts a new window (commits of the previous one may be replaced again).
  void sync(const std::function<bool(FactorId)>& is_active);

  Offer offer(const CorrespondenceKey& key) const;
  /// Records the factor added for `key` after an allowed offer(); throws std::logic_error for a
  /// refused key (a culled key must never come back).
  void commit(const CorrespondenceKey& key, FactorId id);

  /// Forgets every key with i or j at or before `keyframe` (it left the window).
  void forgetUpTo(KeyframeId keyframe);

  /// Frame i's tallies: its live keys, its culled keys, and N^all = live + culled.
  std::size_t activeCount(KeyframeId i) const;
  std::size_t culledCount(KeyframeId i) const;
  std::size_t frameAll(KeyframeId i) const { return activeCount(i) + culledCount(i); }
  /// Keys of the pair (i, j), culled included.
  std::size_t pairCount(KeyframeId i, KeyframeId j) const;
  bool isCulled(const CorrespondenceKey& key) const;
  /// The live factor of a key.
  std::optional<FactorId> factorOf(const CorrespondenceKey& key) const;

 private:
  struct Entry {
    FactorId id = 0;
    bool culled = false;
    std::uint64_t window = 0;  // the sync() count at its last commit
  };
  int max_per_pair_;
  std::uint64_t window_ = 0;
  std::map<CorrespondenceKey, Entry> entries_;
};

}  // namespace vilog::lidar
