#include "graph/calibration_observability.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "graph/factor_cost_function.h"
#include "graph/linear_system.h"
#include "state/state_registry.h"

namespace vilog::kernel {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

bool isFeature(const std::string& name) { return name.compare(0, 5, "feat/") == 0; }

// Union-find over feature indices: features that share a factor are eliminated together.
int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// X = A⁻ B for a symmetric positive semi-definite A: a pivoted LDLᵀ of the diagonally scaled
// D^-½ A D^-½ (so that a direction a weak factor observes — a GNSS fix's 1/σ² of ~1e3 beside the
// IMU's ~1e9 — is not mistaken for a gauge), its pivots below `relative` × the largest taken as
// zero: a generalised inverse. For the Schur complement of a PSD matrix the result does not
// depend on which generalised inverse is used (range(B) ⊆ range(A)), so the gauge drops out.
Eigen::MatrixXd solveGeneralized(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                 double relative) {
  if (A.rows() == 0) return Eigen::MatrixXd::Zero(0, B.cols());
  Eigen::VectorXd scale(A.rows());
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    scale[i] = A(i, i) > 0.0 ? 1.0 / std::sqrt(A(i, i)) : 1.0;
  }
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(scale.asDiagonal() * A * scale.asDiagonal());
  const Eigen::VectorXd d = ldlt.vectorD();
  const double largest = d.cwiseAbs().maxCoeff();
  Eigen::MatrixXd X = ldlt.transpositionsP() * (scale.asDiagonal() * B);
  ldlt.matrixL().solveInPlace(X);
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    if (d[i] > relative * largest && d[i] > 0.0) {
      X.row(i) /= d[i];
    } else {
      X.row(i).setZero();
    }
  }
  ldlt.matrixU().solveInPlace(X);
  return scale.asDiagonal() * (ldlt.transpositionsP().transpose() * X);
}

// The Schur complement of the last `keep` dimensions: H_kk − H_ke H_ee⁻ H_ek.
Eigen::MatrixXd schurKeepLast(const Eigen::MatrixXd& H, int keep) {
  const int e = static_cast<int>(H.rows()) - keep;
  if (e == 0) return H;
  const Eigen::MatrixXd X =
      solveGeneralized(H.topLeftCorner(e, e), H.topRightCorner(e, keep), 1e-10);
  return H.bottomRightCorner(keep, keep) - H.bottomLeftCorner(keep, e) * X;
}

constexpr double kPivotRelative = 1e-10;

}  // namespace

std::vector<SensorObservability> computeCalibrationObservability(
    const ObservabilityProblem& problem, const StateRegistryImpl& registry) {
  std::vector<SensorObservability> out;
  if (problem.calibration.empty()) return out;

  // The dense system over η (non-feature variables) then Θ (every sensor's θ, sensor by sensor).
  std::vector<std::string> order;
  std::vector<std::string> features;
  for (const std::string& name : problem.variables) {
    (isFeature(name) ? features : order).push_back(name);
  }
  const std::size_t eta_blocks = order.size();
  for (const auto& [sensor, blocks] : problem.calibration) order.insert(order.end(), blocks.begin(), blocks.end());
  std::map<std::string, int> offset_of;
  int dim = 0;
  for (const std::string& name : order) {
    offset_of[name] = dim;
    dim += registry.info(name)->tangent_size;
  }
  int eta_dim = 0;
  for (std::size_t i = 0; i < eta_blocks; ++i) eta_dim += registry.info(order[i])->tangent_size;
  const int theta_dim = dim - eta_dim;
  if (theta_dim == 0) return out;

  // Per block: its place in H and its PlusJacobian at the current value, computed once.
  struct BlockData {
    int offset = -1;  // -1: a feature (eliminated) or a block held fixed (not in H)
    int feature = -1;
    int ambient = 0;
    int tangent = 0;
    RowMatrix plus;
  };
  std::map<std::string, BlockData> data;
  auto blockData = [&](const std::string& name) -> const BlockData& {
    auto it = data.find(name);
    if (it != data.end()) return it->second;
    BlockData d;
    const BlockInfo* info = registry.info(name);
    if (info == nullptr) throw std::invalid_argument("observability: unknown block '" + name + "'");
    d.ambient = info->ambient_size;
    d.tangent = info->tangent_size;
    d.plus.resize(d.ambient, d.tangent);
    registry.sdkManifold(name).plusJacobian(registry.find(name), d.plus.data());
    if (const auto o = offset_of.find(name); o != offset_of.end()) d.offset = o->second;
    return data.emplace(name, std::move(d)).first->second;
  };
  std::map<std::string, int> feature_index;
  for (std::size_t i = 0; i < features.size(); ++i) {
    feature_index[features[i]] = static_cast<int>(i);
    // Touch it so that its entry says "feature".
    blockData(features[i]);
    data[features[i]].feature = static_cast<int>(i);
  }

  // One factor's whitened tangent Jacobians, block by block (blocks held fixed are skipped).
  struct Jacobian {
    const BlockData* block;
    Eigen::MatrixXd J;  // rows × tangent
  };
  auto jacobiansOf = [&](const Factor& f, std::vector<Jacobian>& out) {
    out.clear();
    const int rows = f.residualDim();
    const std::size_t n = f.blocks().size();
    std::vector<RowMatrix> ambient(n);
    std::vector<double*> ptrs(n, nullptr);
    std::vector<const BlockData*> blocks(n);
    for (std::size_t k = 0; k < n; ++k) {
      blocks[k] = &blockData(f.blocks()[k]);
      ambient[k].resize(rows, blocks[k]->ambient);
      ptrs[k] = ambient[k].data();
    }
    Eigen::VectorXd e(rows);
    if (!evaluateFactor(f, registry, e.data(), ptrs.data())) return false;
    for (std::size_t k = 0; k < n; ++k) {
      if (blocks[k]->offset < 0 && blocks[k]->feature < 0) continue;
      out.push_back({blocks[k], ambient[k] * blocks[k]->plus});
    }
    return true;
  };
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(dim, dim);
  auto accumulate = [&](const std::vector<Jacobian>& jacobians) {
    for (const Jacobian& a : jacobians) {
      if (a.block->offset < 0) continue;
      for (const Jacobian& b : jacobians) {
        if (b.block->offset < 0) continue;
        H.block(a.block->offset, b.block->offset, a.block->tangent, b.block->tangent).noalias() +=
            a.J.transpose() * b.J;
      }
    }
  };

  // Factors without a feature go straight into H. A factor on one 1-D feature (an inverse
  // depth) is the common case: its feature's information h_ff and coupling h are gathered and
  // the feature eliminated by a rank-one update, H −= h hᵀ / h_ff, over the blocks it touches.
  // Features coupled with each other, or of more dimensions, are grouped and eliminated through
  // their own small system.
  std::vector<int> parent(features.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<std::vector<const Factor*>> by_feature(features.size());
  std::vector<Jacobian> jacobians;
  for (const Factor* f : problem.measurement_factors) {
    int first = -1;
    for (const std::string& b : f->blocks()) {
      const auto it = feature_index.find(b);
      if (it == feature_index.end()) continue;
      if (first < 0) {
        first = it->second;
      } else {
        parent[findRoot(parent, it->second)] = findRoot(parent, first);
      }
    }
    if (first >= 0) {
      by_feature[first].push_back(f);
    } else if (jacobiansOf(*f, jacobians)) {
      accumulate(jacobians);
    }
  }
  std::map<int, std::vector<const Factor*>> groups;  // coupled or multi-dimensional features
  std::vector<std::pair<const BlockData*, Eigen::RowVectorXd>> coupling;
  std::vector<int> members(features.size(), 0);  // per root: its features with factors
  for (std::size_t i = 0; i < features.size(); ++i) {
    if (!by_feature[i].empty()) ++members[findRoot(parent, static_cast<int>(i))];
  }
  for (std::size_t i = 0; i < features.size(); ++i) {
    if (by_feature[i].empty()) continue;
    const int root = findRoot(parent, static_cast<int>(i));
    const bool alone = data[features[i]].tangent == 1 && members[root] == 1;
    if (!alone) {
      auto& group = groups[root];
      group.insert(group.end(), by_feature[i].begin(), by_feature[i].end());
      continue;
    }
    double h_ff = 0.0;
    coupling.clear();
    for (const Factor* f : by_feature[i]) {
      if (!jacobiansOf(*f, jacobians)) continue;
      accumulate(jacobians);
      const Jacobian* jf = nullptr;
      for (const Jacobian& j : jacobians) {
        if (j.block->feature == static_cast<int>(i)) jf = &j;
      }
      if (jf == nullptr) continue;
      h_ff += jf->J.squaredNorm();
      for (const Jacobian& j : jacobians) {
        if (j.block->offset < 0) continue;
        Eigen::RowVectorXd h = jf->J.transpose() * j.J;
        auto at = std::find_if(coupling.begin(), coupling.end(),
                               [&](const auto& c) { return c.first == j.block; });
        if (at == coupling.end()) {
          coupling.emplace_back(j.block, std::move(h));
        } else {
          at->second += h;
        }
      }
    }
    if (!(h_ff > 0.0)) continue;  // unobserved: no information to eliminate
    for (const auto& [a, ha] : coupling) {
      for (const auto& [b, hb] : coupling) {
        H.block(a->offset, b->offset, a->tangent, b->tangent).noalias() -=
            ha.transpose() * hb / h_ff;
      }
    }
  }
  for (const auto& [root, factors] : groups) {
    std::vector<std::string> local;  // the group's features first, then the blocks of H
    std::vector<std::string> connected;
    for (const Factor* f : factors) {
      for (const std::string& b : f->blocks()) {
        const bool feature = feature_index.count(b) != 0;
        std::vector<std::string>& list = feature ? local : connected;
        if (!feature && !offset_of.count(b)) continue;  // held fixed
        if (std::find(list.begin(), list.end(), b) == list.end()) list.push_back(b);
      }
    }
    int feature_dim = 0;
    for (const std::string& b : local) feature_dim += registry.info(b)->tangent_size;
    local.insert(local.end(), connected.begin(), connected.end());
    LinearSystem group;
    linearize(factors, registry, local, group);
    const Eigen::MatrixXd reduced = schurKeepLast(group.H, group.dim() - feature_dim);
    int at = 0;
    for (const std::string& a : connected) {
      const int sa = registry.info(a)->tangent_size;
      int bt = 0;
      for (const std::string& b : connected) {
        const int sb = registry.info(b)->tangent_size;
        H.block(offset_of[a], offset_of[b], sa, sb) += reduced.block(at, bt, sa, sb);
        bt += sb;
      }
      at += sa;
    }
  }

  // Λ_Θ: η eliminated through a generalised inverse.
  const Eigen::MatrixXd lambda_all = schurKeepLast(0.5 * (H + H.transpose()), theta_dim);

  // The scale: the calibration priors' information diagonal.
  LinearSystem priors;
  std::vector<std::string> theta_order(order.begin() + static_cast<std::ptrdiff_t>(eta_blocks), order.end());
  linearize(problem.prior_factors, registry, theta_order, priors);

  int sensor_first = 0;
  for (const auto& [sensor, blocks] : problem.calibration) {
    SensorObservability s;
    s.result.sensor = sensor;
    s.result.blocks = blocks;
    int n = 0;
    for (const std::string& b : blocks) {
      s.offsets.push_back(n);
      s.sizes.push_back(registry.info(b)->tangent_size);
      n += s.sizes.back();
    }
    s.result.tangent_size = n;
    // This sensor's θ with the other sensors' calibration eliminated: move it last.
    std::vector<int> perm;
    for (int i = 0; i < theta_dim; ++i) {
      if (i < sensor_first || i >= sensor_first + n) perm.push_back(i);
    }
    for (int i = 0; i < n; ++i) perm.push_back(sensor_first + i);
    Eigen::MatrixXd permuted(theta_dim, theta_dim);
    for (int r = 0; r < theta_dim; ++r) {
      for (int c = 0; c < theta_dim; ++c) permuted(r, c) = lambda_all(perm[r], perm[c]);
    }
    const Eigen::MatrixXd lambda = schurKeepLast(permuted, n);
    s.sigma = Eigen::VectorXd::Ones(n);
    for (int i = 0; i < n; ++i) {
      const double info = priors.H(sensor_first + i, sensor_first + i);
      if (info > 0.0 && std::isfinite(info)) s.sigma[i] = 1.0 / std::sqrt(info);
    }
    const Eigen::MatrixXd scaled = s.sigma.asDiagonal() * lambda * s.sigma.asDiagonal();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (scaled + scaled.transpose()));
    s.result.eigenvalues.resize(n);
    s.result.directions.resize(static_cast<std::size_t>(n) * n);
    s.result.held.resize(n);
    for (int i = 0; i < n; ++i) {
      const double value = eig.eigenvalues()[i];
      s.result.eigenvalues[i] = value;
      for (int k = 0; k < n; ++k) s.result.directions[static_cast<std::size_t>(i) * n + k] = eig.eigenvectors()(k, i);
      const bool held = !(value >= problem.hold_below);
      s.result.held[i] = held ? 1 : 0;
      if (!held) ++s.result.rank;
    }
    out.push_back(std::move(s));
    sensor_first += n;
  }
  return out;
}

Eigen::MatrixXd freeBasisOfBlock(const SensorObservability& observability, std::size_t index) {
  const CalibrationObservability& r = observability.result;
  const int first = observability.offsets.at(index);
  const int size = observability.sizes.at(index);
  const int n = r.tangent_size;
  // The held directions' parts in this block (scaled coordinates).
  std::vector<Eigen::VectorXd> parts;
  for (int i = 0; i < n; ++i) {
    if (!r.held[i]) continue;
    Eigen::VectorXd part(size);
    for (int k = 0; k < size; ++k) part[k] = r.directions[static_cast<std::size_t>(i) * n + first + k];
    if (part.norm() > 1e-6) parts.push_back(part);
  }
  Eigen::MatrixXd free_z;
  if (parts.empty()) {
    free_z = Eigen::MatrixXd::Identity(size, size);
  } else {
    Eigen::MatrixXd held(size, static_cast<Eigen::Index>(parts.size()));
    for (std::size_t j = 0; j < parts.size(); ++j) held.col(static_cast<Eigen::Index>(j)) = parts[j];
    // An orthonormal basis of the whole space whose first columns span the held parts.
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(held);
    const Eigen::Index rank = qr.rank();
    const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(size, size);
    free_z = Q.rightCols(size - rank);
  }
  return observability.sigma.segment(first, size).asDiagonal() * free_z;
}

}  // namespace vilog::kernel
