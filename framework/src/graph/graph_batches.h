#pragma once
#include <map>
#include <string>
#include <vector>

#include "vilog/graph_access.h"

namespace vilog::kernel {

class GraphManager;

/// The WindowBatch one sensor gets in emit() (and in MarginalizationBatch::changes()): adds go
/// into the graph at once under the sensor's name; retire() only touches the sensor's own
/// factors (another's, or an inactive one, is logged and ignored). Remembers what it added, so
/// that a sensor that throws half way can be rolled back.
class SensorWindowBatch final : public WindowBatch {
 public:
  SensorWindowBatch(GraphManager& graph, std::string owner)
      : graph_(graph), owner_(std::move(owner)) {}
  FactorId add(std::shared_ptr<const Factor> factor) override;
  void retire(FactorId id) override;
  const std::vector<FactorId>& added() const { return added_; }

 private:
  GraphManager& graph_;
  std::string owner_;
  std::vector<FactorId> added_;
};

/// The MarginalizationBatch one sensor gets in onMarginalize(): collects the blocks it names for
/// marginalisation and the blocks it re-anchors (a block named both ways is an error: the
/// re-anchoring is refused and logged, the block is marginalised).
class SensorMarginalizationBatch final : public MarginalizationBatch {
 public:
  SensorMarginalizationBatch(GraphManager& graph, std::string owner, KeyframeId leaving)
      : changes_(graph, owner), owner_(std::move(owner)), leaving_(leaving) {}
  KeyframeId leaving() const override { return leaving_; }
  void marginalize(const std::string& block) override { marginalize_.push_back(block); }
  void reanchor(const std::string& block, KeyframeId new_anchor) override {
    reanchor_[block] = new_anchor;
  }
  WindowBatch& changes() override { return changes_; }

  const std::string& owner() const { return owner_; }
  const std::vector<std::string>& toMarginalize() const { return marginalize_; }
  const std::map<std::string, KeyframeId>& toReanchor() const { return reanchor_; }

 private:
  SensorWindowBatch changes_;
  std::string owner_;
  KeyframeId leaving_;
  std::vector<std::string> marginalize_;
  std::map<std::string, KeyframeId> reanchor_;
};

}  // namespace vilog::kernel
