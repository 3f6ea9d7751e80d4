#include "graph/marginalization_prior.h"

#include <stdexcept>

#include "vilog/so3.h"

namespace vilog::kernel {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

const vilog::Manifold& manifoldOf(ManifoldKind kind, int size,
                                  std::unique_ptr<vilog::Manifold>& storage) {
  switch (kind) {
    case ManifoldKind::kSO3: storage = std::make_unique<SO3Manifold>(); break;
    case ManifoldKind::kPose: storage = std::make_unique<PoseManifold>(); break;
    case ManifoldKind::kEuclidean: storage = std::make_unique<EuclideanManifold>(size); break;
  }
  return *storage;
}

// The offset of the rotation part in the tangent of a block of `kind` (-1: none).
int rotationOffset(ManifoldKind kind) {
  switch (kind) {
    case ManifoldKind::kSO3: return 0;
    case ManifoldKind::kPose: return 3;
    case ManifoldKind::kEuclidean: return -1;
  }
  return -1;
}

}  // namespace

bool isNavPoseBlock(const std::string& name) {
  return startsWith(name, "nav/") && endsWith(name, "/pose");
}

bool isNavSpeedBiasBlock(const std::string& name) {
  return startsWith(name, "nav/") && endsWith(name, "/speed_bias");
}

std::vector<std::string> MarginalizationPrior::names(const std::vector<Block>& blocks) {
  std::vector<std::string> out;
  for (const Block& b : blocks) out.push_back(b.name);
  return out;
}

MarginalizationPrior::MarginalizationPrior(KeyframeId keyframe, std::vector<Block> blocks,
                                           Eigen::MatrixXd A, Eigen::VectorXd e0)
    : Factor(modality::kPrior, keyframe, static_cast<int>(e0.size()), names(blocks)),
      blocks_(std::move(blocks)),
      A_(std::move(A)),
      e0_(std::move(e0)) {
  int offset = 0;
  for (const Block& b : blocks_) {
    if (static_cast<int>(b.x0.size()) != b.ambient_size) {
      throw std::invalid_argument("marginalisation prior: block '" + b.name +
                                  "' has a linearisation point of the wrong size");
    }
    offsets_.push_back(offset);
    offset += b.tangent_size;
  }
  if (A_.cols() != offset || A_.rows() != e0_.size()) {
    throw std::invalid_argument("marginalisation prior: A is " + std::to_string(A_.rows()) + "x" +
                                std::to_string(A_.cols()) + ", expected " +
                                std::to_string(e0_.size()) + "x" + std::to_string(offset));
  }
}

bool MarginalizationPrior::evaluate(const double* const* parameters, double* residuals,
                                    double** jacobians) const {
  const int rows = static_cast<int>(e0_.size());
  const int n = static_cast<int>(A_.cols());
  Eigen::VectorXd dx(n);
  std::unique_ptr<vilog::Manifold> storage;
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    const Block& b = blocks_[i];
    const vilog::Manifold& m = manifoldOf(b.kind, b.ambient_size, storage);
    if (!m.minus(parameters[i], b.x0.data(), dx.data() + offsets_[i])) return false;
  }
  Eigen::Map<Eigen::VectorXd>(residuals, rows) = A_ * dx + e0_;
  if (jacobians == nullptr) return true;
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    if (jacobians[i] == nullptr) continue;
    const Block& b = blocks_[i];
    Eigen::MatrixXd tangent = A_.middleCols(offsets_[i], b.tangent_size);
    const int rot = rotationOffset(b.kind);
    if (rot >= 0) {
      const Eigen::Vector3d dtheta = dx.segment<3>(offsets_[i] + rot);
      tangent.middleCols(rot, 3) = tangent.middleCols(rot, 3) * so3::leftJacobianInverse(dtheta);
    }
    const vilog::Manifold& m = manifoldOf(b.kind, b.ambient_size, storage);
    RowMatrix minus_jacobian(b.tangent_size, b.ambient_size);
    if (!m.minusJacobian(parameters[i], minus_jacobian.data())) return false;
    Eigen::Map<RowMatrix>(jacobians[i], rows, b.ambient_size) = tangent * minus_jacobian;
  }
  return true;
}

std::shared_ptr<MarginalizationPrior> MarginalizationPrior::transformed(
    const Pose& T_new_old) const {
  const Eigen::Matrix3d R = T_new_old.q.toRotationMatrix();
  std::vector<Block> blocks = blocks_;
  Eigen::MatrixXd A = A_;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    Block& b = blocks[i];
    if (isNavPoseBlock(b.name) && b.kind == ManifoldKind::kPose) {
      const Pose old_pose = Pose::fromArray(b.x0.data());
      const Pose new_pose(R * old_pose.p + T_new_old.p, (T_new_old.q * old_pose.q).normalized());
      new_pose.toArray(b.x0.data());
      A.middleCols(offsets_[i], 3) = A.middleCols(offsets_[i], 3) * R.transpose();
      A.middleCols(offsets_[i] + 3, 3) = A.middleCols(offsets_[i] + 3, 3) * R.transpose();
    } else if (isNavSpeedBiasBlock(b.name) && b.ambient_size >= 3) {
      Eigen::Map<Eigen::Vector3d> v(b.x0.data());
      v = R * Eigen::Vector3d(v);
      A.middleCols(offsets_[i], 3) = A.middleCols(offsets_[i], 3) * R.transpose();
    }
  }
  return std::make_shared<MarginalizationPrior>(keyframe(), std::move(blocks), std::move(A), e0_);
}

}  // namespace vilog::kernel
