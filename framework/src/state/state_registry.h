#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "vilog/ids.h"
#include "vilog/manifold.h"
#include "vilog/state_registry.h"

// Ceres stays out of this header (it is included by most of the kernel): the registry speaks
// of ceres::Problem and ceres::Manifold by pointer only.
namespace ceres {
class Manifold;
class Problem;
}  // namespace ceres

namespace vilog::kernel {

class ManifoldSet;

/// The kernel's state registry (DESIGN.md, "State registry"): every optimised quantity is a
/// named block with a manifold kind, an owner, an anchor keyframe and a status.
///
/// Storage: one heap array per block, so a block's address stays the same from create() to
/// remove() whatever else is created or removed; the solver works on it in place.
/// Names are unique among live blocks (a marginalised block is live until remove()).
/// Iteration (names(), blocks(), ownedBy()) is in creation order, so that everything built
/// from the registry is deterministic.
///
/// Errors throw std::invalid_argument naming the block: a duplicate or empty name, an unknown
/// name, a null, non-finite or (for rotations) non-unit initial value, a Euclidean size < 1.
/// Quaternions within 1e-6 of unit norm are accepted and stored normalised.
///
/// Every block's manifold is the one shared instance of its kind in the ManifoldSet; a
/// ceres::Problem the blocks are registered on must use DO_NOT_TAKE_OWNERSHIP
/// (windowProblemOptions()) and must not outlive that set.
/// Thread-compatible: const methods may run concurrently, mutations need exclusive access.
class StateRegistryImpl final : public vilog::StateRegistry {
 public:
  /// Uses `manifolds` (shared with other registries of the run) or, when null, a set of its own.
  explicit StateRegistryImpl(std::shared_ptr<ManifoldSet> manifolds = nullptr);
  ~StateRegistryImpl() override;
  StateRegistryImpl(const StateRegistryImpl&) = delete;
  StateRegistryImpl& operator=(const StateRegistryImpl&) = delete;

  // --- vilog::StateRegistry (the plugins' view) ---
  double* create(const std::string& name, ManifoldKind kind, int euclidean_size,
                 const double* initial, const std::string& owner,
                 KeyframeId anchor = kNoKeyframe) override;
  double* find(const std::string& name) override;
  const double* find(const std::string& name) const override;
  const BlockInfo* info(const std::string& name) const override;
  /// Throws for an unknown or a marginalised block (it has left the window).
  void setConstant(const std::string& name, bool constant) override;
  /// Every live block of `owner` (any status, marginalised included), in creation order.
  std::vector<std::string> ownedBy(const std::string& owner) const override;

  // --- kernel only ---
  /// Destroys a block and frees its storage. The caller removes it from any ceres::Problem
  /// first (Problem::RemoveParameterBlock), since the Problem keeps the address.
  void remove(const std::string& name);

  /// Marks a block as having left the window into the marginalisation prior. Its values stay
  /// readable until remove(); registerOn() skips it from then on.
  void markMarginalized(const std::string& name);

  /// Re-anchors a block at keyframe `anchor` (e.g. a feature whose anchor keyframe leaves).
  void setAnchor(const std::string& name, KeyframeId anchor);

  /// Number of live blocks.
  std::size_t size() const { return by_name_.size(); }
  bool contains(const std::string& name) const { return by_name_.count(name) != 0; }

  /// The names of every live block, in creation order.
  std::vector<std::string> names() const;
  /// The info of every live block, in creation order (pointers valid until that block's
  /// remove()).
  std::vector<const BlockInfo*> blocks() const;

  /// The name of the block whose storage is `values`, or nullptr (e.g. to map a Ceres
  /// parameter block back to the registry).
  const std::string* nameOf(const double* values) const;

  /// The shared ceres manifold of a block (for Problem::AddParameterBlock and
  /// ceres::GradientChecker). Throws for an unknown name.
  ceres::Manifold* manifold(const std::string& name) const;
  /// The SDK manifold of a block (same operations, without Ceres). Throws for an unknown name.
  const vilog::Manifold& sdkManifold(const std::string& name) const;

  /// The set the manifolds come from.
  const std::shared_ptr<ManifoldSet>& manifolds() const { return manifolds_; }

  /// Adds one live, non-marginalised block to `problem` with its shared manifold (repeating it
  /// is harmless) and applies its status: SetParameterBlockConstant for a constant block,
  /// SetParameterBlockVariable for an active one. Throws for an unknown or a marginalised
  /// block.
  void registerOn(const std::string& name, ceres::Problem& problem) const;
  /// registerOn() for every live, non-marginalised block, in creation order. Marginalised
  /// blocks are not touched (the graph manager removes them from the problem).
  void registerAllOn(ceres::Problem& problem) const;

 private:
  struct Block;
  Block& blockOrThrow(const std::string& name, const char* operation) const;
  void registerBlock(const Block& block, ceres::Problem& problem) const;

  std::shared_ptr<ManifoldSet> manifolds_;
  std::unordered_map<std::string, std::unique_ptr<Block>> by_name_;
  std::map<std::uint64_t, Block*> by_sequence_;
  std::unordered_map<const double*, Block*> by_address_;
  std::uint64_t next_sequence_ = 0;
};

}  // namespace vilog::kernel
