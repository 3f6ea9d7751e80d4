// The calibration observability (eq. 18) as the kernel computed it before issue 9's fast path
// (commit 798451e): every factor's rows in square-root form, features projected out of their
// own rows, the navigation states eliminated block by block by column-pivoted Householder QR.
// Test-only: the reference the fast path (features folded in through their information) is
// compared against, window by window (calibration_observability_equivalence_test.cpp).
#pragma once
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "graph/calibration_observability.h"
#include "graph/factor_cost_function.h"
#include "graph/linear_system.h"
#include "state/state_registry.h"

namespace vilog::kernel::reference {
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

// A block's column of the unit-column J_η whose remaining norm falls below this is null (a
// gauge). Urban IG's weakest observed navigation directions keep ~3e-8 and give the same Λ_θ
// with any threshold from 1e-10 to 1e-7; numerically differentiated factors blur an exact gauge
// (the synthetic gauge test, tests/graph/calibration_hold_test.cpp, reads it as observed at 1e-10).
constexpr double kRankRelative = 1e-8;

}  // namespace

inline std::vector<SensorObservability> computeCalibrationObservability(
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
  // The window's whitened Jacobian in square-root form, in blocks of rows: each over the
  // non-feature variables η it touches and over Θ (the calibration). Features are projected out
  // of the rows of their own factors first (the rows times the orthogonal complement of the
  // feature columns: a null-space projection, exact for any rank of those columns).
  // A block of rows: over some η blocks (indices into `order`, ascending) and over Θ.
  struct RowBlock {
    std::vector<int> blocks;
    Eigen::MatrixXd J;  // rows × (the blocks' tangent sizes, side by side)
    Eigen::MatrixXd T;  // rows × theta_dim
  };
  std::map<int, int> block_at;  // offset in H -> index in `order`
  std::vector<int> tangent_of(eta_blocks);
  for (std::size_t i = 0; i < eta_blocks; ++i) {
    block_at[offset_of[order[i]]] = static_cast<int>(i);
    tangent_of[i] = registry.info(order[i])->tangent_size;
  }
  std::vector<RowBlock> row_blocks;
  auto appendRows = [&](const Eigen::MatrixXd& J, const std::vector<const BlockData*>& blocks,
                        const std::vector<int>& columns) {
    RowBlock rb;
    std::vector<std::pair<int, std::size_t>> eta;  // (index in order, k)
    rb.T = Eigen::MatrixXd::Zero(J.rows(), theta_dim);
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      const BlockData& blk = *blocks[k];
      if (blk.offset >= eta_dim) {
        rb.T.middleCols(blk.offset - eta_dim, blk.tangent) += J.middleCols(columns[k], blk.tangent);
      } else {
        eta.emplace_back(block_at.at(blk.offset), k);
      }
    }
    std::sort(eta.begin(), eta.end());
    int n = 0;
    for (const auto& e : eta) n += tangent_of[e.first];
    rb.J = Eigen::MatrixXd::Zero(J.rows(), n);
    int at = 0;
    for (const auto& [index, k] : eta) {
      if (!rb.blocks.empty() && rb.blocks.back() == index) {  // a block twice in one factor
        rb.J.middleCols(at - tangent_of[index], tangent_of[index]) +=
            J.middleCols(columns[k], tangent_of[index]);
        continue;
      }
      rb.blocks.push_back(index);
      rb.J.middleCols(at, tangent_of[index]) = J.middleCols(columns[k], tangent_of[index]);
      at += tangent_of[index];
    }
    rb.J.conservativeResize(Eigen::NoChange, at);
    row_blocks.push_back(std::move(rb));
  };
  // A factor's (or a stack of factors') Jacobian over the blocks of H, columns side by side.
  auto stack = [&](const std::vector<const Factor*>& factors, std::vector<const BlockData*>& feats,
                   std::vector<const BlockData*>& blocks, Eigen::MatrixXd& J_feat,
                   Eigen::MatrixXd& J_rest) {
    std::vector<std::pair<int, std::vector<Jacobian>>> all;  // a factor's rows, its Jacobians
    int rows = 0;
    for (const Factor* f : factors) {
      std::vector<Jacobian> j;
      if (!jacobiansOf(*f, j)) continue;
      rows += f->residualDim();
      for (const Jacobian& a : j) {
        std::vector<const BlockData*>& list = a.block->feature >= 0 ? feats : blocks;
        if (std::find(list.begin(), list.end(), a.block) == list.end()) list.push_back(a.block);
      }
      all.emplace_back(f->residualDim(), std::move(j));
    }
    auto columnsOf = [](const std::vector<const BlockData*>& list, std::map<const BlockData*, int>& at) {
      int n = 0;
      for (const BlockData* b : list) {
        at[b] = n;
        n += b->tangent;
      }
      return n;
    };
    std::map<const BlockData*, int> at;
    const int nf = columnsOf(feats, at);
    std::map<const BlockData*, int> at_rest;
    const int nr = columnsOf(blocks, at_rest);
    J_feat = Eigen::MatrixXd::Zero(rows, nf);
    J_rest = Eigen::MatrixXd::Zero(rows, nr);
    int row = 0;
    for (const auto& [m, j] : all) {
      for (const Jacobian& a : j) {
        if (a.block->feature >= 0) {
          J_feat.block(row, at[a.block], m, a.block->tangent) = a.J;
        } else {
          J_rest.block(row, at_rest[a.block], m, a.block->tangent) = a.J;
        }
      }
      row += m;
    }
  };
  auto columnsOfBlocks = [](const std::vector<const BlockData*>& blocks) {
    std::vector<int> columns;
    int n = 0;
    for (const BlockData* b : blocks) {
      columns.push_back(n);
      n += b->tangent;
    }
    return columns;
  };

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
      continue;
    }
    if (!jacobiansOf(*f, jacobians)) continue;
    std::vector<const BlockData*> blocks;
    for (const Jacobian& a : jacobians) {
      if (a.block->offset >= 0) blocks.push_back(a.block);
    }
    if (blocks.empty()) continue;
    const std::vector<int> columns = columnsOfBlocks(blocks);
    Eigen::MatrixXd J(f->residualDim(), columns.back() + blocks.back()->tangent);
    std::size_t k = 0;
    for (const Jacobian& a : jacobians) {
      if (a.block->offset < 0) continue;
      J.middleCols(columns[k], a.block->tangent) = a.J;
      ++k;
    }
    appendRows(J, blocks, columns);
  }
  std::map<int, std::vector<const Factor*>> groups;  // a feature group: its factors
  for (std::size_t i = 0; i < features.size(); ++i) {
    if (by_feature[i].empty()) continue;
    std::vector<const Factor*>& group = groups[findRoot(parent, static_cast<int>(i))];
    group.insert(group.end(), by_feature[i].begin(), by_feature[i].end());
  }
  for (const auto& [root, factors] : groups) {
    std::vector<const BlockData*> feats;
    std::vector<const BlockData*> blocks;
    Eigen::MatrixXd J_feat;
    Eigen::MatrixXd J_rest;
    stack(factors, feats, blocks, J_feat, J_rest);
    if (blocks.empty() || J_rest.rows() == 0) continue;
    Eigen::MatrixXd projected;
    if (J_feat.cols() == 1) {  // one inverse depth: J − j (jᵀ J) / jᵀ j
      const double jj = J_feat.col(0).squaredNorm();
      projected = jj > 0.0 ? Eigen::MatrixXd(J_rest - J_feat * (J_feat.transpose() * J_rest) / jj)
                           : J_rest;
    } else {
      const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(J_feat);
      const Eigen::Index rank = qr.rank();
      const Eigen::MatrixXd QtJ = qr.householderQ().transpose() * J_rest;
      projected = QtJ.bottomRows(QtJ.rows() - rank);
    }
    appendRows(projected, blocks, columnsOfBlocks(blocks));
  }

  // Λ_Θ = J_Θᵀ (I − P_η) J_Θ, P_η the projection on the range of J_η, by eliminating the η
  // blocks one at a time in square-root form: the rows touching block i (its factors' and those
  // carried from earlier eliminations) go through a column-pivoted Householder QR of block i's
  // columns; the rows below its rank, free of block i, are carried to their next block (or, with
  // no η block left, are rows of Λ_Θ's square root). Columns of J_η are scaled to unit norm
  // first (the range is unchanged), so that the rank test is relative to each column's own
  // information. In square-root form the weakest observed directions of the navigation states
  // (a GNSS-pinned position beside the IMU's information: ~1e-15 of it in H) keep ~1e-8 of the
  // singular values, far above the rounding of an exact gauge; an elimination in H (a pivoted
  // LDLᵀ) confused the two and read a lever arm on a straight road as observed (urban IG: scaled
  // eigenvalues up to 75 where this gives ~1e-4).
  Eigen::VectorXd column_norm = Eigen::VectorXd::Zero(eta_dim);
  std::vector<int> first_column(eta_blocks, 0);
  for (std::size_t i = 1; i < eta_blocks; ++i) first_column[i] = first_column[i - 1] + tangent_of[i - 1];
  for (const RowBlock& rb : row_blocks) {
    int at = 0;
    for (int index : rb.blocks) {
      column_norm.segment(first_column[index], tangent_of[index]) +=
          rb.J.middleCols(at, tangent_of[index]).colwise().squaredNorm().transpose();
      at += tangent_of[index];
    }
  }
  for (Eigen::Index c = 0; c < column_norm.size(); ++c) {
    column_norm[c] = column_norm[c] > 0.0 ? 1.0 / std::sqrt(column_norm[c]) : 1.0;
  }
  std::vector<std::vector<RowBlock>> bucket(eta_blocks);
  Eigen::MatrixXd lambda_all = Eigen::MatrixXd::Zero(theta_dim, theta_dim);
  for (RowBlock& rb : row_blocks) {
    int at = 0;
    for (int index : rb.blocks) {
      rb.J.middleCols(at, tangent_of[index]) *=
          column_norm.segment(first_column[index], tangent_of[index]).asDiagonal();
      at += tangent_of[index];
    }
    if (rb.blocks.empty()) {
      lambda_all.noalias() += rb.T.transpose() * rb.T;
    } else {
      const int first = rb.blocks.front();
      bucket[static_cast<std::size_t>(first)].push_back(std::move(rb));
    }
  }
  row_blocks.clear();
  for (std::size_t i = 0; i < eta_blocks; ++i) {
    std::vector<RowBlock>& here = bucket[i];
    if (here.empty()) continue;
    std::vector<int> blocks;  // the union, ascending (block i first)
    int rows = 0;
    for (const RowBlock& rb : here) {
      blocks.insert(blocks.end(), rb.blocks.begin(), rb.blocks.end());
      rows += static_cast<int>(rb.J.rows());
    }
    std::sort(blocks.begin(), blocks.end());
    blocks.erase(std::unique(blocks.begin(), blocks.end()), blocks.end());
    std::map<int, int> column;
    int cols = 0;
    for (int index : blocks) {
      column[index] = cols;
      cols += tangent_of[index];
    }
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(rows, cols + theta_dim);
    int row = 0;
    for (const RowBlock& rb : here) {
      int at = 0;
      for (int index : rb.blocks) {
        M.block(row, column[index], rb.J.rows(), tangent_of[index]) = rb.J.middleCols(at, tangent_of[index]);
        at += tangent_of[index];
      }
      M.block(row, cols, rb.T.rows(), theta_dim) = rb.T;
      row += static_cast<int>(rb.J.rows());
    }
    here.clear();
    const int nb = tangent_of[i];
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(M.leftCols(nb));
    int rank = 0;
    const Eigen::Index diag = std::min<Eigen::Index>(rows, nb);
    for (Eigen::Index k = 0; k < diag; ++k) {
      if (std::abs(qr.matrixQR()(k, k)) > kRankRelative) ++rank;
    }
    Eigen::MatrixXd rest = M.rightCols(cols - nb + theta_dim);
    rest.applyOnTheLeft(qr.householderQ().transpose());
    Eigen::MatrixXd carried = rest.bottomRows(rows - rank);
    if (carried.rows() > carried.cols()) {  // keep the Gram matrix, drop the extra rows
      const Eigen::HouseholderQR<Eigen::MatrixXd> compress(carried);
      carried = compress.matrixQR().topRows(carried.cols()).triangularView<Eigen::Upper>();
    }
    if (carried.rows() == 0) continue;
    RowBlock next;
    next.blocks.assign(blocks.begin() + 1, blocks.end());
    next.J = carried.leftCols(cols - nb);
    next.T = carried.rightCols(theta_dim);
    if (next.blocks.empty()) {
      lambda_all.noalias() += next.T.transpose() * next.T;
    } else {
      bucket[static_cast<std::size_t>(next.blocks.front())].push_back(std::move(next));
    }
  }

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

}  // namespace vilog::kernel::reference
