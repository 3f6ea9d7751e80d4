#pragma once
#include <string>
#include <vector>

#include "vilog/export.h"
#include "vilog/ids.h"
#include "vilog/manifold.h"

namespace vilog {

/// Whether the solver moves a block, holds it, or it has left the window into the prior.
enum class BlockStatus { kActive, kConstant, kMarginalized };

/// What the registry knows of one block.
struct BlockInfo {
  std::string name;
  ManifoldKind kind = ManifoldKind::kEuclidean;
  int ambient_size = 0;
  int tangent_size = 0;
  /// The sensor (or "kernel") that created the block and answers for it at marginalisation.
  std::string owner;
  /// The keyframe the block is anchored at (kNoKeyframe for calibration blocks).
  KeyframeId anchor = kNoKeyframe;
  BlockStatus status = BlockStatus::kActive;
};

/// The plugins' view of the state registry. Blocks are created here, found by name, and their
/// storage address stays the same while the block lives (the solver works on it in place).
/// Names follow vilog/state_names.h. Errors (a duplicate name, an unknown name, a wrong size)
/// throw std::invalid_argument naming the block.
class VILOG_API StateRegistry {
 public:
  virtual ~StateRegistry();

  /// Creates a block of `kind` (size `euclidean_size` for kEuclidean, ignored otherwise),
  /// initialised from `initial` (ambient size values), owned by `owner`, anchored at `anchor`.
  /// Returns its storage.
  virtual double* create(const std::string& name, ManifoldKind kind, int euclidean_size,
                         const double* initial, const std::string& owner,
                         KeyframeId anchor = kNoKeyframe) = 0;

  /// The storage of a live block, or nullptr when there is none of that name.
  virtual double* find(const std::string& name) = 0;
  virtual const double* find(const std::string& name) const = 0;

  /// What is known of a block, or nullptr.
  virtual const BlockInfo* info(const std::string& name) const = 0;

  /// Holds a block fixed in the solver (true) or lets it move again (false).
  virtual void setConstant(const std::string& name, bool constant) = 0;

  /// Every live block owned by `owner`, in creation order.
  virtual std::vector<std::string> ownedBy(const std::string& owner) const = 0;
};

}  // namespace vilog
