#include "correspondence_book.h"

#include <stdexcept>
#include <string>

namespace vilog::lidar {
namespace {

std::string keyText(const CorrespondenceKey& key) {
  return "lidar correspondence (keyframe " + std::to_string(key.i) + ", point " +
         std::to_string(key.point) + ", keyframe " + std::to_string(key.j) + ")";
}

}  // namespace

CorrespondenceBook::CorrespondenceBook(int max_per_pair) : max_per_pair_(max_per_pair) {
  if (max_per_pair < 1) {
    throw std::invalid_argument("lidar correspondences: at most N a pair needs N >= 1, not " +
                                std::to_string(max_per_pair));
  }
}

void CorrespondenceBook::sync(const std::function<bool(FactorId)>& is_active) {
  for (auto& [key, entry] : entries_) {
    if (!entry.culled && !is_active(entry.id)) entry.culled = true;
  }
  ++window_;
}

CorrespondenceBook::Offer CorrespondenceBook::offer(const CorrespondenceKey& key) const {
  Offer out;
  const auto it = entries_.find(key);
  if (it != entries_.end()) {
    if (it->second.culled) {
      out.decision = Decision::kCulled;
    } else if (it->second.window == window_) {
      out.decision = Decision::kPending;
    } else {
      out.decision = Decision::kReplace;
      out.retire = it->second.id;
    }
    return out;
  }
  out.decision = pairCount(key.i, key.j) >= static_cast<std::size_t>(max_per_pair_)
                     ? Decision::kPairFull
                     : Decision::kNew;
  return out;
}

void CorrespondenceBook::commit(const CorrespondenceKey& key, FactorId id) {
  const Offer o = offer(key);
  if (!o.allowed()) throw std::logic_error(keyText(key) + ": committed although refused");
  Entry& entry = entries_[key];
  entry.id = id;
  entry.culled = false;
  entry.window = window_;
}

void CorrespondenceBook::forgetUpTo(KeyframeId keyframe) {
  for (auto it = entries_.begin(); it != entries_.end();) {
    if (it->first.i <= keyframe || it->first.j <= keyframe) {
      it = entries_.erase(it);
    } else {
      ++it;
    }
  }
}

std::size_t CorrespondenceBook::activeCount(KeyframeId i) const {
  std::size_t n = 0;
  for (auto it = entries_.lower_bound(CorrespondenceKey{i, 0, kNoKeyframe});
       it != entries_.end() && it->first.i == i; ++it) {
    if (!it->second.culled) ++n;
  }
  return n;
}

std::size_t CorrespondenceBook::culledCount(KeyframeId i) const {
  std::size_t n = 0;
  for (auto it = entries_.lower_bound(CorrespondenceKey{i, 0, kNoKeyframe});
       it != entries_.end() && it->first.i == i; ++it) {
    if (it->second.culled) ++n;
  }
  return n;
}

std::size_t CorrespondenceBook::pairCount(KeyframeId i, KeyframeId j) const {
  std::size_t n = 0;
  for (auto it = entries_.lower_bound(CorrespondenceKey{i, 0, j});
       it != entries_.end() && it->first.i == i && it->first.j == j; ++it) {
    ++n;
  }
  return n;
}

bool CorrespondenceBook::isCulled(const CorrespondenceKey& key) const {
  const auto it = entries_.find(key);
  return it != entries_.end() && it->second.culled;
}

std::optional<FactorId> CorrespondenceBook::factorOf(const CorrespondenceKey& key) const {
  const auto it = entries_.find(key);
  if (it == entries_.end() || it->second.culled) return std::nullopt;
  return it->second.id;
}

}  // namespace vilog::lidar
