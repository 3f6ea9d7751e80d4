#include "graph/graph_batches.h"

#include "graph/graph_manager.h"

namespace vilog::kernel {

FactorId SensorWindowBatch::add(std::shared_ptr<const Factor> factor) {
  const FactorId id = graph_.addFactor(owner_, std::move(factor));
  added_.push_back(id);
  return id;
}

void SensorWindowBatch::retire(FactorId id) { graph_.retireFactor(owner_, id); }

}  // namespace vilog::kernel
