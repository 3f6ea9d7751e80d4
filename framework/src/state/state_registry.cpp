#include "state/state_registry.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <ceres/problem.h>

#include "state/ceres_manifold.h"

namespace vilog::kernel {

struct StateRegistryImpl::Block {
  BlockInfo info;
  std::unique_ptr<double[]> values;
  CeresManifold* manifold = nullptr;
  std::uint64_t sequence = 0;
};

namespace {

// Quaternions further than this from unit norm are a caller's mistake, not rounding.
constexpr double kUnitNormTolerance = 1e-6;

std::string quoted(const std::string& name) { return "state block '" + name + "'"; }

// Validates `initial` for a block of `kind` and copies it, normalised, into `out`.
void copyInitial(const std::string& name, ManifoldKind kind, int ambient, const double* initial,
                 double* out) {
  for (int i = 0; i < ambient; ++i) {
    if (!std::isfinite(initial[i])) {
      std::ostringstream message;
      message << quoted(name) << ": initial value [" << i << "] is not finite (" << initial[i]
              << ")";
      throw std::invalid_argument(message.str());
    }
    out[i] = initial[i];
  }
  if (kind == ManifoldKind::kEuclidean) return;
  double* q = out + (kind == ManifoldKind::kPose ? 3 : 0);
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (std::abs(norm - 1.0) > kUnitNormTolerance) {
    std::ostringstream message;
    message << quoted(name) << ": initial quaternion (x y z w) [" << q[0] << ", " << q[1] << ", "
            << q[2] << ", " << q[3] << "] has norm " << norm << ", expected 1";
    throw std::invalid_argument(message.str());
  }
  for (int i = 0; i < 4; ++i) q[i] /= norm;
}

}  // namespace

StateRegistryImpl::StateRegistryImpl(std::shared_ptr<ManifoldSet> manifolds)
    : manifolds_(manifolds ? std::move(manifolds) : std::make_shared<ManifoldSet>()) {}

StateRegistryImpl::~StateRegistryImpl() = default;

double* StateRegistryImpl::create(const std::string& name, ManifoldKind kind,
                                  int euclidean_size, const double* initial,
                                  const std::string& owner, KeyframeId anchor) {
  if (name.empty()) throw std::invalid_argument("state block: empty name");
  if (by_name_.count(name) != 0) {
    throw std::invalid_argument(quoted(name) + " already exists (owner '" +
                                by_name_.at(name)->info.owner + "')");
  }
  if (kind == ManifoldKind::kEuclidean && euclidean_size < 1) {
    throw std::invalid_argument(quoted(name) + ": Euclidean size must be >= 1, got " +
                                std::to_string(euclidean_size));
  }
  if (initial == nullptr) throw std::invalid_argument(quoted(name) + ": null initial value");

  auto block = std::make_unique<Block>();
  block->info.name = name;
  block->info.kind = kind;
  block->info.ambient_size = ambientSize(kind, euclidean_size);
  block->info.tangent_size = tangentSize(kind, euclidean_size);
  block->info.owner = owner;
  block->info.anchor = anchor;
  block->info.status = BlockStatus::kActive;
  block->values = std::make_unique<double[]>(block->info.ambient_size);
  copyInitial(name, kind, block->info.ambient_size, initial, block->values.get());
  block->manifold = manifolds_->get(kind, euclidean_size);
  block->sequence = next_sequence_++;

  Block* raw = block.get();
  by_name_.emplace(name, std::move(block));
  by_sequence_.emplace(raw->sequence, raw);
  by_address_.emplace(raw->values.get(), raw);
  return raw->values.get();
}

double* StateRegistryImpl::find(const std::string& name) {
  const auto it = by_name_.find(name);
  return it == by_name_.end() ? nullptr : it->second->values.get();
}

const double* StateRegistryImpl::find(const std::string& name) const {
  const auto it = by_name_.find(name);
  return it == by_name_.end() ? nullptr : it->second->values.get();
}

const BlockInfo* StateRegistryImpl::info(const std::string& name) const {
  const auto it = by_name_.find(name);
  return it == by_name_.end() ? nullptr : &it->second->info;
}

StateRegistryImpl::Block& StateRegistryImpl::blockOrThrow(const std::string& name,
                                                          const char* operation) const {
  const auto it = by_name_.find(name);
  if (it == by_name_.end()) {
    throw std::invalid_argument(std::string(operation) + ": unknown " + quoted(name));
  }
  return *it->second;
}

void StateRegistryImpl::setConstant(const std::string& name, bool constant) {
  Block& block = blockOrThrow(name, "setConstant");
  if (block.info.status == BlockStatus::kMarginalized) {
    throw std::invalid_argument("setConstant: " + quoted(name) + " is marginalised");
  }
  block.info.status = constant ? BlockStatus::kConstant : BlockStatus::kActive;
}

std::vector<std::string> StateRegistryImpl::ownedBy(const std::string& owner) const {
  std::vector<std::string> names;
  for (const auto& [sequence, block] : by_sequence_) {
    if (block->info.owner == owner) names.push_back(block->info.name);
  }
  return names;
}

void StateRegistryImpl::remove(const std::string& name) {
  const auto it = by_name_.find(name);
  if (it == by_name_.end()) throw std::invalid_argument("remove: unknown " + quoted(name));
  by_address_.erase(it->second->values.get());
  by_sequence_.erase(it->second->sequence);
  // By iterator: `name` may be the block's own info.name (e.g. from nameOf()).
  by_name_.erase(it);
}

void StateRegistryImpl::markMarginalized(const std::string& name) {
  blockOrThrow(name, "markMarginalized").info.status = BlockStatus::kMarginalized;
}

void StateRegistryImpl::setAnchor(const std::string& name, KeyframeId anchor) {
  blockOrThrow(name, "setAnchor").info.anchor = anchor;
}

std::vector<std::string> StateRegistryImpl::names() const {
  std::vector<std::string> names;
  names.reserve(by_sequence_.size());
  for (const auto& [sequence, block] : by_sequence_) names.push_back(block->info.name);
  return names;
}

std::vector<const BlockInfo*> StateRegistryImpl::blocks() const {
  std::vector<const BlockInfo*> infos;
  infos.reserve(by_sequence_.size());
  for (const auto& [sequence, block] : by_sequence_) infos.push_back(&block->info);
  return infos;
}

const std::string* StateRegistryImpl::nameOf(const double* values) const {
  const auto it = by_address_.find(values);
  return it == by_address_.end() ? nullptr : &it->second->info.name;
}

ceres::Manifold* StateRegistryImpl::manifold(const std::string& name) const {
  return blockOrThrow(name, "manifold").manifold;
}

const vilog::Manifold& StateRegistryImpl::sdkManifold(const std::string& name) const {
  return blockOrThrow(name, "sdkManifold").manifold->sdk();
}

void StateRegistryImpl::registerBlock(const Block& block, ceres::Problem& problem) const {
  double* values = block.values.get();
  problem.AddParameterBlock(values, block.info.ambient_size, block.manifold);
  if (block.info.status == BlockStatus::kConstant) {
    problem.SetParameterBlockConstant(values);
  } else {
    problem.SetParameterBlockVariable(values);
  }
}

void StateRegistryImpl::registerOn(const std::string& name, ceres::Problem& problem) const {
  const Block& block = blockOrThrow(name, "registerOn");
  if (block.info.status == BlockStatus::kMarginalized) {
    throw std::invalid_argument("registerOn: " + quoted(name) + " is marginalised");
  }
  registerBlock(block, problem);
}

void StateRegistryImpl::registerAllOn(ceres::Problem& problem) const {
  for (const auto& [sequence, block] : by_sequence_) {
    if (block->info.status != BlockStatus::kMarginalized) registerBlock(*block, problem);
  }
}

}  // namespace vilog::kernel
