#include "graph/linear_system.h"

#include <map>

#include <Eigen/Eigenvalues>

#include "graph/factor_cost_function.h"
#include "state/state_registry.h"

namespace vilog::kernel {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

int linearize(const std::vector<const Factor*>& factors, const StateRegistryImpl& registry,
              const std::vector<std::string>& order, LinearSystem& out) {
  out.blocks = order;
  out.offsets.clear();
  out.tangent_sizes.clear();
  std::map<std::string, int> index;
  int dim = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const BlockInfo* info = registry.info(order[i]);
    if (info == nullptr) throw std::invalid_argument("linearize: unknown block '" + order[i] + "'");
    index[order[i]] = static_cast<int>(i);
    out.offsets.push_back(dim);
    out.tangent_sizes.push_back(info->tangent_size);
    dim += info->tangent_size;
  }
  out.H = Eigen::MatrixXd::Zero(dim, dim);
  out.g = Eigen::VectorXd::Zero(dim);

  int failures = 0;
  for (const Factor* factor : factors) {
    const int rows = factor->residualDim();
    const std::size_t n = factor->blocks().size();
    std::vector<RowMatrix> ambient(n);
    std::vector<double*> jacobian_ptrs(n, nullptr);
    std::vector<int> slot(n, -1);
    for (std::size_t k = 0; k < n; ++k) {
      const auto it = index.find(factor->blocks()[k]);
      const BlockInfo* info = registry.info(factor->blocks()[k]);
      if (info == nullptr) {
        throw std::invalid_argument("linearize: unknown block '" + factor->blocks()[k] + "'");
      }
      ambient[k].resize(rows, info->ambient_size);
      jacobian_ptrs[k] = ambient[k].data();
      if (it != index.end()) slot[k] = it->second;
    }
    Eigen::VectorXd e(rows);
    if (!evaluateFactor(*factor, registry, e.data(), jacobian_ptrs.data())) {
      ++failures;
      continue;
    }
    // Tangent Jacobians of the blocks in the order.
    std::vector<std::pair<int, Eigen::MatrixXd>> tangent;
    for (std::size_t k = 0; k < n; ++k) {
      if (slot[k] < 0) continue;
      const std::string& name = factor->blocks()[k];
      const BlockInfo* info = registry.info(name);
      RowMatrix plus(info->ambient_size, info->tangent_size);
      registry.sdkManifold(name).plusJacobian(registry.find(name), plus.data());
      tangent.emplace_back(slot[k], ambient[k] * plus);
    }
    for (const auto& [a, Ja] : tangent) {
      const int oa = out.offsets[a];
      const int sa = out.tangent_sizes[a];
      out.g.segment(oa, sa) += Ja.transpose() * e;
      for (const auto& [b, Jb] : tangent) {
        out.H.block(oa, out.offsets[b], sa, out.tangent_sizes[b]) += Ja.transpose() * Jb;
      }
    }
  }
  return failures;
}

Eigen::MatrixXd pseudoInverseSymmetric(const Eigen::MatrixXd& H, double threshold) {
  if (H.rows() == 0) return H;
  const Eigen::MatrixXd sym = 0.5 * (H + H.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(sym);
  const Eigen::VectorXd values = eig.eigenvalues();
  Eigen::VectorXd inverse(values.size());
  for (int i = 0; i < values.size(); ++i) {
    inverse[i] = values[i] > threshold ? 1.0 / values[i] : 0.0;
  }
  return eig.eigenvectors() * inverse.asDiagonal() * eig.eigenvectors().transpose();
}

void schurComplement(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, int m, double threshold,
                     Eigen::MatrixXd& H_reduced, Eigen::VectorXd& g_reduced) {
  const int r = static_cast<int>(H.rows()) - m;
  const Eigen::MatrixXd H_mm_inv = pseudoInverseSymmetric(H.topLeftCorner(m, m), threshold);
  const Eigen::MatrixXd H_rm = H.bottomLeftCorner(r, m);
  const Eigen::MatrixXd K = H_rm * H_mm_inv;
  H_reduced = H.bottomRightCorner(r, r) - K * H.topRightCorner(m, r);
  H_reduced = 0.5 * (H_reduced + H_reduced.transpose());
  g_reduced = g.tail(r) - K * g.head(m);
}

void squareRootForm(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, double threshold,
                    Eigen::MatrixXd& A, Eigen::VectorXd& e0) {
  const int n = static_cast<int>(H.rows());
  if (n == 0) {
    A.resize(0, 0);
    e0.resize(0);
    return;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (H + H.transpose()));
  std::vector<int> kept;
  for (int i = 0; i < n; ++i) {
    if (eig.eigenvalues()[i] > threshold) kept.push_back(i);
  }
  A.resize(static_cast<int>(kept.size()), n);
  e0.resize(static_cast<int>(kept.size()));
  for (std::size_t row = 0; row < kept.size(); ++row) {
    const double lambda = eig.eigenvalues()[kept[row]];
    const Eigen::VectorXd u = eig.eigenvectors().col(kept[row]);
    A.row(static_cast<int>(row)) = std::sqrt(lambda) * u.transpose();
    e0[static_cast<int>(row)] = u.dot(g) / std::sqrt(lambda);
  }
}

}  // namespace vilog::kernel

namespace vilog::kernel {

bool eliminateUncoupledBlocks(const LinearSystem& system, int count, double threshold,
                              Eigen::MatrixXd& H_reduced, Eigen::VectorXd& g_reduced) {
  const int m = count == 0 ? 0
                           : system.offsets[static_cast<std::size_t>(count - 1)] +
                                 system.tangent_sizes[static_cast<std::size_t>(count - 1)];
  for (int i = 0; i < count; ++i) {
    for (int j = i + 1; j < count; ++j) {
      const auto block = system.H.block(system.offsets[i], system.offsets[j],
                                        system.tangent_sizes[i], system.tangent_sizes[j]);
      if (!block.isZero(0.0)) return false;
    }
  }
  const int r = system.dim() - m;
  Eigen::MatrixXd H = system.H.bottomRightCorner(r, r);
  Eigen::VectorXd g = system.g.tail(r);
  for (int i = 0; i < count; ++i) {
    const int o = system.offsets[i];
    const int s = system.tangent_sizes[i];
    const Eigen::MatrixXd inverse = pseudoInverseSymmetric(system.H.block(o, o, s, s), threshold);
    const Eigen::MatrixXd H_ri = system.H.block(m, o, r, s);
    const Eigen::MatrixXd K = H_ri * inverse;
    H.noalias() -= K * H_ri.transpose();
    g.noalias() -= K * system.g.segment(o, s);
  }
  H_reduced = 0.5 * (H + H.transpose());
  g_reduced = g;
  return true;
}

}  // namespace vilog::kernel
