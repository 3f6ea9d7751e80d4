#include "graph/calibration_observability.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string_view>
#include <unordered_map>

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

// C (ta × tb, column-major, leading dimension ldc) += Aᵀ B over `rows` rows of row-major A
// (rows × ta) and B (rows × tb) with row stride `stride`; only the upper triangle (i ≤ j) when
// `upper`. The small products of the features' information, written so that the inner loop runs
// down a column of C.
void addTransposeProduct(double* C, Eigen::Index ldc, const double* A, const double* B,
                         Eigen::Index stride, int rows, int ta, int tb, bool upper) {
  if (rows == 2) {  // a reprojection factor's: both rows in one pass over C's column
    const double* a0 = A;
    const double* a1 = A + stride;
    for (int j = 0; j < tb; ++j) {
      double* c = C + j * ldc;
      const double b0 = B[j];
      const double b1 = B[stride + j];
      const int end = upper ? std::min(j + 1, ta) : ta;
      for (int i = 0; i < end; ++i) c[i] += a0[i] * b0 + a1[i] * b1;
    }
    return;
  }
  for (int j = 0; j < tb; ++j) {
    double* c = C + j * ldc;
    const int end = upper ? std::min(j + 1, ta) : ta;
    for (int r = 0; r < rows; ++r) {
      const double b = B[r * stride + j];
      const double* a = A + r * stride;
      for (int i = 0; i < end; ++i) c[i] += a[i] * b;
    }
  }
}

// C (ta × tb, column-major) −= a bᵀ · scale; only the upper triangle when `upper`.
void subtractOuter(double* C, Eigen::Index ldc, const double* a, const double* b, double scale,
                   int ta, int tb, bool upper) {
  for (int j = 0; j < tb; ++j) {
    double* c = C + j * ldc;
    const double bj = b[j] * scale;
    const int end = upper ? std::min(j + 1, ta) : ta;
    for (int i = 0; i < end; ++i) c[i] -= a[i] * bj;
  }
}

// A block's column of the unit-column J_η whose remaining norm falls below this is null (a
// gauge). Urban IG's weakest observed navigation directions keep ~3e-8 and give the same Λ_θ
// with any threshold from 1e-10 to 1e-7; numerically differentiated factors blur an exact gauge
// (the synthetic gauge test, tests/graph/calibration_hold_test.cpp, reads it as observed at 1e-10).
constexpr double kRankRelative = 1e-8;

}  // namespace

ObservabilityJacobians linearizeObservability(const ObservabilityProblem& problem,
                                              const StateRegistryImpl& registry) {
  ObservabilityJacobians out;
  out.calibration = problem.calibration;
  out.hold_below = problem.hold_below;

  // The blocks: η (non-feature variables), Θ, features.
  std::vector<std::string> names;
  std::vector<std::string> features;
  for (const std::string& name : problem.variables) {
    (isFeature(name) ? features : names).push_back(name);
  }
  out.eta_blocks = static_cast<int>(names.size());
  std::vector<std::string> theta_order;
  for (const auto& [sensor, blocks] : problem.calibration) {
    theta_order.insert(theta_order.end(), blocks.begin(), blocks.end());
  }
  out.theta_blocks = static_cast<int>(theta_order.size());
  names.insert(names.end(), theta_order.begin(), theta_order.end());
  names.insert(names.end(), features.begin(), features.end());

  // Per block: where it is, its storage, its PlusJacobian at the current value (computed once).
  struct BlockData {
    int index = -1;  // into out.tangent; -1: held fixed (its columns dropped)
    int ambient = 0;
    int tangent = 0;
    const double* values = nullptr;
    bool identity = true;  // PlusJacobian = I (Euclidean blocks): the ambient Jacobian is it
    RowMatrix plus;
  };
  std::vector<BlockData> data;
  std::unordered_map<std::string_view, int> data_of;  // views into `names` or the factors' names
  auto addBlock = [&](const std::string& name, int index) {
    BlockData d;
    const BlockInfo* info = registry.info(name);
    if (info == nullptr) throw std::invalid_argument("observability: unknown block '" + name + "'");
    d.index = index;
    d.ambient = info->ambient_size;
    d.tangent = info->tangent_size;
    d.values = registry.find(name);
    d.plus.resize(d.ambient, d.tangent);
    registry.sdkManifold(name).plusJacobian(d.values, d.plus.data());
    d.identity = d.ambient == d.tangent && d.plus.isIdentity(0.0);
    data.push_back(std::move(d));
    return static_cast<int>(data.size()) - 1;
  };
  data.reserve(names.size());
  data_of.reserve(2 * names.size());
  int eta_dim = 0;
  int theta_dim = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const int at = addBlock(names[i], static_cast<int>(i));
    data_of.emplace(names[i], at);
    const int t = data[static_cast<std::size_t>(at)].tangent;
    out.tangent.push_back(t);
    if (static_cast<int>(i) < out.eta_blocks) {
      out.first.push_back(eta_dim);
      eta_dim += t;
    } else if (static_cast<int>(i) < out.eta_blocks + out.theta_blocks) {
      out.first.push_back(theta_dim);
      theta_dim += t;
    } else {
      out.first.push_back(0);
    }
  }
  out.eta_dim = eta_dim;
  out.theta_dim = theta_dim;
  if (theta_dim == 0) return out;

  // Each factor once: ambient Jacobians into reused buffers, then its tangent Jacobians.
  std::vector<int> block_of;
  std::vector<const double*> parameters;
  std::vector<int> ambient_sizes;
  std::vector<double> ambient;
  std::vector<double*> pointers;
  std::vector<double> residual;
  std::vector<std::pair<const std::string*, int>> previous;  // the previous factor's blocks
  out.factors.reserve(problem.measurement_factors.size());
  out.entries.reserve(problem.measurement_factors.size() * 5);
  out.values.reserve(problem.measurement_factors.size() * 64);
  for (const Factor* f : problem.measurement_factors) {
    const std::vector<std::string>& blocks = f->blocks();
    const int rows = f->residualDim();
    block_of.clear();
    parameters.clear();
    ambient_sizes.clear();
    int total = 0;
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      const std::string& name = blocks[k];
      // Consecutive factors mostly share blocks in the same places (a feature's anchor, the
      // extrinsic, the feature): compare with the previous factor's name before hashing.
      int index;
      if (k < previous.size() && *previous[k].first == name) {
        index = previous[k].second;
      } else {
        auto it = data_of.find(name);
        if (it == data_of.end()) it = data_of.emplace(name, addBlock(name, -1)).first;
        index = it->second;
      }
      const BlockData& d = data[static_cast<std::size_t>(index)];
      block_of.push_back(index);
      parameters.push_back(d.values);
      ambient_sizes.push_back(d.ambient);
      total += d.ambient;
    }
    previous.clear();
    for (std::size_t k = 0; k < blocks.size(); ++k) previous.emplace_back(&blocks[k], block_of[k]);
    ambient.resize(static_cast<std::size_t>(rows) * total);
    residual.resize(static_cast<std::size_t>(rows));
    pointers.clear();
    std::size_t at = 0;
    for (int size : ambient_sizes) {
      pointers.push_back(ambient.data() + at);
      at += static_cast<std::size_t>(rows) * size;
    }
    if (!evaluateFactor(*f, parameters.data(), ambient_sizes.data(), residual.data(),
                        pointers.data())) {
      continue;
    }
    ObservabilityJacobians::FactorRows fr{rows, static_cast<int>(out.entries.size()), 0};
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      const BlockData& d = data[static_cast<std::size_t>(block_of[k])];
      if (d.index < 0) continue;
      const std::size_t place = out.values.size();
      out.values.resize(place + static_cast<std::size_t>(rows) * d.tangent);
      if (d.identity) {
        std::copy(pointers[k], pointers[k] + static_cast<std::size_t>(rows) * d.ambient,
                  out.values.data() + place);
      } else {
        Eigen::Map<RowMatrix>(out.values.data() + place, rows, d.tangent).noalias() =
            Eigen::Map<const RowMatrix>(pointers[k], rows, d.ambient) * d.plus;
      }
      out.entries.push_back({d.index, place});
      ++fr.count;
    }
    if (fr.count > 0) out.factors.push_back(fr);
  }

  // The scale: the calibration priors' information diagonal.
  LinearSystem priors;
  linearize(problem.prior_factors, registry, theta_order, priors);
  out.prior_information = priors.H.rows() == theta_dim ? Eigen::VectorXd(priors.H.diagonal())
                                                       : Eigen::VectorXd::Zero(theta_dim);
  return out;
}

std::vector<SensorObservability> computeCalibrationObservability(
    const ObservabilityProblem& problem, const StateRegistryImpl& registry) {
  return computeCalibrationObservability(linearizeObservability(problem, registry));
}

std::vector<SensorObservability> computeCalibrationObservability(
    const ObservabilityJacobians& L) {
  std::vector<SensorObservability> out;
  if (L.calibration.empty() || L.theta_dim == 0) return out;
  const int eta_blocks = L.eta_blocks;
  const int theta_begin = L.eta_blocks;
  const int feature_begin = L.eta_blocks + L.theta_blocks;
  const int eta_dim = L.eta_dim;
  const int theta_dim = L.theta_dim;
  const int feature_count = static_cast<int>(L.tangent.size()) - feature_begin;
  auto isEta = [&](int b) { return b < theta_begin; };
  auto isTheta = [&](int b) { return b >= theta_begin && b < feature_begin; };
  auto jacobian = [&](const ObservabilityJacobians::Entry& e, int rows) {
    return Eigen::Map<const RowMatrix>(L.values.data() + e.at, rows, L.tangent[e.block]);
  };

  // A block of rows of the window's whitened Jacobian in square-root form: over some η blocks
  // (ascending) and over Θ.
  struct RowBlock {
    std::vector<int> blocks;
    Eigen::MatrixXd J;  // rows × (the blocks' tangent sizes, side by side)
    Eigen::MatrixXd T;  // rows × theta_dim
  };
  std::vector<RowBlock> row_blocks;
  // Rows J over `blocks` (indices into L's blocks, columns side by side at `columns`; features
  // absent) as a RowBlock: Θ parts summed into T, η blocks sorted, a block named twice summed.
  auto appendRows = [&](const Eigen::Ref<const Eigen::MatrixXd>& J, const std::vector<int>& blocks,
                        const std::vector<int>& columns) {
    RowBlock rb;
    std::vector<std::pair<int, std::size_t>> eta;  // (block, k)
    rb.T = Eigen::MatrixXd::Zero(J.rows(), theta_dim);
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      const int b = blocks[k];
      if (isTheta(b)) {
        rb.T.middleCols(L.first[b], L.tangent[b]) += J.middleCols(columns[k], L.tangent[b]);
      } else {
        eta.emplace_back(b, k);
      }
    }
    std::sort(eta.begin(), eta.end());
    int n = 0;
    for (const auto& e : eta) n += L.tangent[e.first];
    rb.J = Eigen::MatrixXd::Zero(J.rows(), n);
    int at = 0;
    for (const auto& [b, k] : eta) {
      if (!rb.blocks.empty() && rb.blocks.back() == b) {
        rb.J.middleCols(at - L.tangent[b], L.tangent[b]) += J.middleCols(columns[k], L.tangent[b]);
        continue;
      }
      rb.blocks.push_back(b);
      rb.J.middleCols(at, L.tangent[b]) = J.middleCols(columns[k], L.tangent[b]);
      at += L.tangent[b];
    }
    rb.J.conservativeResize(Eigen::NoChange, at);
    row_blocks.push_back(std::move(rb));
  };

  // Features: union-find over the factors that touch them; the rest go in as rows.
  std::vector<int> parent(static_cast<std::size_t>(feature_count));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<std::vector<int>> by_feature(static_cast<std::size_t>(feature_count));
  std::vector<int> blocks;
  std::vector<int> columns;
  for (std::size_t fi = 0; fi < L.factors.size(); ++fi) {
    const ObservabilityJacobians::FactorRows& f = L.factors[fi];
    int first = -1;
    for (int e = f.first; e < f.first + f.count; ++e) {
      const int b = L.entries[static_cast<std::size_t>(e)].block;
      if (b < feature_begin) continue;
      const int i = b - feature_begin;
      if (first < 0) {
        first = i;
      } else {
        parent[findRoot(parent, i)] = findRoot(parent, first);
      }
    }
    if (first >= 0) {
      by_feature[static_cast<std::size_t>(first)].push_back(static_cast<int>(fi));
      continue;
    }
    blocks.clear();
    columns.clear();
    int n = 0;
    for (int e = f.first; e < f.first + f.count; ++e) {
      const int b = L.entries[static_cast<std::size_t>(e)].block;
      blocks.push_back(b);
      columns.push_back(n);
      n += L.tangent[b];
    }
    Eigen::MatrixXd J(f.rows, n);
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      J.middleCols(columns[k], L.tangent[blocks[k]]) =
          jacobian(L.entries[static_cast<std::size_t>(f.first) + k], f.rows);
    }
    appendRows(J, blocks, columns);
  }
  std::map<int, std::vector<int>> groups;  // a feature group (its root): its factors
  for (int i = 0; i < feature_count; ++i) {
    if (by_feature[static_cast<std::size_t>(i)].empty()) continue;
    std::vector<int>& group = groups[findRoot(parent, i)];
    group.insert(group.end(), by_feature[static_cast<std::size_t>(i)].begin(),
                 by_feature[static_cast<std::size_t>(i)].end());
  }

  // The features' information over the η blocks they touch (in η order) and Θ (last): HF, upper
  // triangle. hf_block: η block -> its index among those, hf_col its first column.
  std::vector<int> hf_block(static_cast<std::size_t>(eta_blocks), -1);
  for (const auto& [root, factors] : groups) {
    for (int fi : factors) {
      const ObservabilityJacobians::FactorRows& f = L.factors[static_cast<std::size_t>(fi)];
      for (int e = f.first; e < f.first + f.count; ++e) {
        const int b = L.entries[static_cast<std::size_t>(e)].block;
        if (isEta(b)) hf_block[static_cast<std::size_t>(b)] = 0;
      }
    }
  }
  std::vector<int> hf_eta;  // the η blocks in HF, ascending
  std::vector<int> hf_first;
  int hf_eta_dim = 0;
  for (int b = 0; b < eta_blocks; ++b) {
    if (hf_block[static_cast<std::size_t>(b)] < 0) continue;
    hf_block[static_cast<std::size_t>(b)] = static_cast<int>(hf_eta.size());
    hf_eta.push_back(b);
    hf_first.push_back(hf_eta_dim);
    hf_eta_dim += L.tangent[b];
  }
  const int hf_dim = hf_eta_dim + theta_dim;
  auto hfColumn = [&](int b) {
    return isTheta(b) ? hf_eta_dim + L.first[b] : hf_first[static_cast<std::size_t>(hf_block[static_cast<std::size_t>(b)])];
  };
  Eigen::MatrixXd HF;
  // Per HF η block: the last HF η block it is coupled with (the band of the block Cholesky).
  std::vector<int> last(hf_eta.size());
  std::iota(last.begin(), last.end(), 0);
  if (!groups.empty()) HF = Eigen::MatrixXd::Zero(hf_dim, hf_dim);
  auto couple = [&](int a, int b) {  // two blocks of L, both in HF
    if (isEta(a) && isEta(b)) {
      const int ia = hf_block[static_cast<std::size_t>(a)];
      const int ib = hf_block[static_cast<std::size_t>(b)];
      int& l = last[static_cast<std::size_t>(std::min(ia, ib))];
      l = std::max(l, std::max(ia, ib));
    }
  };
  // HF += Jᵀ J of rows J over `slots` (L block, first column in J), each block once; upper.
  struct Slot {
    int block;
    int column;  // in the rows
    int hf;      // in HF
  };
  std::vector<std::pair<std::size_t, int>> gram_runs;
  // `couple_blocks` false: the caller records the coupling itself (a feature's group at once).
  auto addGram = [&](const Eigen::Ref<const RowMatrix>& J, std::vector<Slot>& slots, bool couple_blocks) {
    const auto by_hf = [](const Slot& a, const Slot& b) { return a.hf < b.hf; };
    if (!std::is_sorted(slots.begin(), slots.end(), by_hf)) std::sort(slots.begin(), slots.end(), by_hf);
    const Eigen::Index stride = J.outerStride();
    const int rows = static_cast<int>(J.rows());
    // Runs of slots adjacent both in HF and in J: one product each pair of runs.
    gram_runs.clear();  // (first slot, width)
    for (std::size_t i = 0; i < slots.size();) {
      std::size_t k = i + 1;
      int width = L.tangent[slots[i].block];
      while (k < slots.size() && slots[k].hf == slots[i].hf + width &&
             slots[k].column == slots[i].column + width) {
        width += L.tangent[slots[k++].block];
      }
      gram_runs.emplace_back(i, width);
      i = k;
    }
    const int nruns = static_cast<int>(gram_runs.size());
    for (int a = 0; a < nruns; ++a) {
      const Slot& sa = slots[gram_runs[static_cast<std::size_t>(a)].first];
      for (int b = a; b < nruns; ++b) {
        const Slot& sb = slots[gram_runs[static_cast<std::size_t>(b)].first];
        addTransposeProduct(&HF(sa.hf, sb.hf), HF.outerStride(), J.data() + sa.column, J.data() + sb.column,
                            stride, rows, gram_runs[static_cast<std::size_t>(a)].second,
                            gram_runs[static_cast<std::size_t>(b)].second, a == b);
      }
    }
    if (!couple_blocks) return;
    for (std::size_t i = 0; i < slots.size(); ++i) {
      for (std::size_t k = i; k < slots.size(); ++k) couple(slots[i].block, slots[k].block);
    }
  };

  std::vector<Slot> slots;
  std::vector<Slot> group_slots;
  std::vector<int> in_group;
  std::vector<std::pair<std::size_t, int>> runs;
  // One buffer for a factor's rows (no allocation per factor): the most rows and columns any
  // factor has, the feature's column included.
  Eigen::Index most_rows = 0, most_columns = 1;
  for (const ObservabilityJacobians::FactorRows& f : L.factors) {
    Eigen::Index columns = 1;
    for (int e = f.first; e < f.first + f.count; ++e) columns += L.tangent[L.entries[static_cast<std::size_t>(e)].block];
    most_rows = std::max<Eigen::Index>(most_rows, f.rows);
    most_columns = std::max(most_columns, columns);
  }
  RowMatrix factor_buffer(most_rows, most_columns);
  // Per block of L: the feature group it was last seen in, and its column in that group's h.
  std::vector<int> in_group_stamp(L.tangent.size(), -1);
  std::vector<int> group_column_of(L.tangent.size(), -1);
  int group_stamp = -1;
  Eigen::VectorXd h;
  for (const auto& [root, factors] : groups) {
    // The common case: one 1-D feature (an inverse depth) and its factors. Each factor's JᵀJ over
    // its other blocks, then the feature eliminated by the rank-one downdate − h hᵀ / (jᵀj),
    // h = Σ J_restᵀ j: the same as projecting the rows through the complement of j.
    bool one_scalar = true;
    int feature = -1;
    for (int fi : factors) {
      const ObservabilityJacobians::FactorRows& f = L.factors[static_cast<std::size_t>(fi)];
      for (int e = f.first; e < f.first + f.count; ++e) {
        const int b = L.entries[static_cast<std::size_t>(e)].block;
        if (b < feature_begin) continue;
        if (feature < 0) feature = b;
        if (b != feature || L.tangent[b] != 1) one_scalar = false;
      }
    }
    if (one_scalar) {
      // The group's blocks in HF order, their columns in h; runs of blocks adjacent in HF (a
      // feature's consecutive keyframes, Θ) are handled as one.
      ++group_stamp;
      group_slots.clear();
      for (int fi : factors) {
        const ObservabilityJacobians::FactorRows& f = L.factors[static_cast<std::size_t>(fi)];
        for (int e = f.first; e < f.first + f.count; ++e) {
          const int b = L.entries[static_cast<std::size_t>(e)].block;
          if (b >= feature_begin || in_group_stamp[static_cast<std::size_t>(b)] == group_stamp) continue;
          in_group_stamp[static_cast<std::size_t>(b)] = group_stamp;
          group_slots.push_back({b, 0, hfColumn(b)});
        }
      }
      std::sort(group_slots.begin(), group_slots.end(), [](const Slot& a, const Slot& b) { return a.hf < b.hf; });
      int group_columns = 0;
      for (Slot& s : group_slots) {
        s.column = group_columns;
        group_column_of[static_cast<std::size_t>(s.block)] = group_columns;
        group_columns += L.tangent[s.block];
      }
      h.setZero(group_columns);
      double jj = 0.0;
      for (int fi : factors) {
        const ObservabilityJacobians::FactorRows& f = L.factors[static_cast<std::size_t>(fi)];
        // The factor's rows over its blocks in HF order (each once; a block named twice summed),
        // the feature last. Slot::column: the column in these rows; `in_group`: in h.
        slots.clear();
        in_group.clear();
        for (int e = f.first; e < f.first + f.count; ++e) {
          const int b = L.entries[static_cast<std::size_t>(e)].block;
          if (b >= feature_begin ||
              std::any_of(slots.begin(), slots.end(), [&](const Slot& x) { return x.block == b; })) {
            continue;
          }
          slots.push_back({b, 0, hfColumn(b)});
        }
        // In HF order (a few blocks: insertion sort).
        for (std::size_t i = 1; i < slots.size(); ++i) {
          for (std::size_t k = i; k > 0 && slots[k].hf < slots[k - 1].hf; --k) std::swap(slots[k], slots[k - 1]);
        }
        for (const Slot& x : slots) in_group.push_back(group_column_of[static_cast<std::size_t>(x.block)]);
        int n = 0;
        for (Slot& s : slots) {
          s.column = n;
          n += L.tangent[s.block];
        }
        auto factor_rows = factor_buffer.topLeftCorner(f.rows, n + 1);
        factor_rows.setZero();
        for (int e = f.first; e < f.first + f.count; ++e) {
          const ObservabilityJacobians::Entry& entry = L.entries[static_cast<std::size_t>(e)];
          if (entry.block >= feature_begin) {
            factor_rows.col(n) += jacobian(entry, f.rows);
            continue;
          }
          const auto s = std::find_if(slots.begin(), slots.end(), [&](const Slot& x) { return x.block == entry.block; });
          factor_rows.middleCols(s->column, L.tangent[entry.block]) += jacobian(entry, f.rows);
        }
        if (n > 0) addGram(factor_rows.leftCols(n), slots, false);
        const Eigen::Index stride = factor_rows.outerStride();
        const double* j = factor_rows.data() + n;
        for (int r = 0; r < f.rows; ++r) jj += j[r * stride] * j[r * stride];
        // h += J_restᵀ j, run by run (blocks adjacent in HF are adjacent in h and in the rows).
        for (std::size_t i = 0; i < slots.size();) {
          std::size_t k = i + 1;
          int width = L.tangent[slots[i].block];
          while (k < slots.size() && slots[k].hf == slots[i].hf + width) width += L.tangent[slots[k++].block];
          addTransposeProduct(h.data() + in_group[i], 1, j, factor_rows.data() + slots[i].column, stride, f.rows,
                              1, width, false);
          i = k;
        }
      }
      // Every pair of the group's blocks is coupled (its factors' pairs and the downdate's).
      for (std::size_t i = 0; i < group_slots.size(); ++i) {
        for (std::size_t k = i; k < group_slots.size(); ++k) couple(group_slots[i].block, group_slots[k].block);
      }
      if (jj > 0.0) {
        // − h hᵀ / jj, run pair by run pair.
        runs.clear();  // (first group slot, width)
        for (std::size_t i = 0; i < group_slots.size();) {
          std::size_t k = i + 1;
          int width = L.tangent[group_slots[i].block];
          while (k < group_slots.size() && group_slots[k].hf == group_slots[i].hf + width) {
            width += L.tangent[group_slots[k++].block];
          }
          runs.emplace_back(i, width);
          i = k;
        }
        for (std::size_t a = 0; a < runs.size(); ++a) {
          const Slot& sa = group_slots[runs[a].first];
          for (std::size_t b = a; b < runs.size(); ++b) {
            const Slot& sb = group_slots[runs[b].first];
            subtractOuter(&HF(sa.hf, sb.hf), HF.outerStride(), h.data() + sa.column, h.data() + sb.column,
                          1.0 / jj, runs[a].second, runs[b].second, a == b);
          }
        }
      }
      continue;
    }
    // Otherwise (several features coupled by a factor, or a feature of more than one
    // dimension): stack the group's rows, project them through the orthogonal complement of the
    // feature columns (a column-pivoted QR: exact for any rank) and add their Gram matrix.
    std::vector<int> feats;
    std::vector<int> rest;
    auto columnOf = [](std::vector<int>& list, int b) {
      auto it = std::find(list.begin(), list.end(), b);
      if (it == list.end()) {
        list.push_back(b);
        it = list.end() - 1;
      }
      return static_cast<int>(it - list.begin());
    };
    int rows = 0;
    for (int fi : factors) {
      const ObservabilityJacobians::FactorRows& f = L.factors[static_cast<std::size_t>(fi)];
      rows += f.rows;
      for (int e = f.first; e < f.first + f.count; ++e) {
        const int b = L.entries[static_cast<std::size_t>(e)].block;
        columnOf(b >= feature_begin ? feats : rest, b);
      }
    }
    auto offsets = [&](const std::vector<int>& list) {
      std::vector<int> at;
      int n = 0;
      for (int b : list) {
        at.push_back(n);
        n += L.tangent[b];
      }
      at.push_back(n);
      return at;
    };
    const std::vector<int> at_feat = offsets(feats);
    const std::vector<int> at_rest = offsets(rest);
    if (rest.empty()) continue;
    Eigen::MatrixXd J_feat = Eigen::MatrixXd::Zero(rows, at_feat.back());
    Eigen::MatrixXd J_rest = Eigen::MatrixXd::Zero(rows, at_rest.back());
    int row = 0;
    for (int fi : factors) {
      const ObservabilityJacobians::FactorRows& f = L.factors[static_cast<std::size_t>(fi)];
      for (int e = f.first; e < f.first + f.count; ++e) {
        const ObservabilityJacobians::Entry& entry = L.entries[static_cast<std::size_t>(e)];
        const int b = entry.block;
        if (b >= feature_begin) {
          J_feat.block(row, at_feat[static_cast<std::size_t>(columnOf(feats, b))], f.rows, L.tangent[b]) += jacobian(entry, f.rows);
        } else {
          J_rest.block(row, at_rest[static_cast<std::size_t>(columnOf(rest, b))], f.rows, L.tangent[b]) += jacobian(entry, f.rows);
        }
      }
      row += f.rows;
    }
    RowMatrix projected;
    if (J_feat.cols() == 1) {
      const double jj = J_feat.col(0).squaredNorm();
      projected = jj > 0.0 ? RowMatrix(J_rest - J_feat * (J_feat.transpose() * J_rest) / jj) : RowMatrix(J_rest);
    } else {
      const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(J_feat);
      const Eigen::Index rank = qr.rank();
      const Eigen::MatrixXd QtJ = qr.householderQ().transpose() * J_rest;
      projected = QtJ.bottomRows(QtJ.rows() - rank);
    }
    slots.clear();
    for (std::size_t k = 0; k < rest.size(); ++k) slots.push_back({rest[k], at_rest[k], hfColumn(rest[k])});
    if (projected.rows() > 0) addGram(projected, slots, true);
  }

  // HF back to square-root rows, η block by η block (a right-looking block Cholesky within the
  // band `last`): block k's rows of HF with the earlier blocks eliminated, A = [S_kk S_k,band
  // S_kΘ], go through an outer-product Cholesky with diagonal pivoting in block k, relative to
  // each coordinate's own feature information (so that a weakly observed coordinate is not taken
  // for the gauge of a strong one); a pivot below kFeaturePivotRelative is the features' gauge
  // and the block's remaining rows are dropped. The rows R_k (≤ block k's tangent size) are rows
  // of the features' square root over blocks k..last[k] and Θ; the band and Θ are updated by
  // −R_kᵀ R_k; what is left on Θ after every η block joins Λ_Θ directly.
  Eigen::MatrixXd lambda_all = Eigen::MatrixXd::Zero(theta_dim, theta_dim);
  if (!groups.empty()) {
    const Eigen::VectorXd own = HF.diagonal();
    RowMatrix A;
    RowMatrix R;
    std::vector<char> done;
    for (std::size_t k = 0; k < hf_eta.size(); ++k) {
      const int c = hf_first[k];
      const int t = L.tangent[hf_eta[k]];
      const int band_end = hf_first[static_cast<std::size_t>(last[k])] + L.tangent[hf_eta[static_cast<std::size_t>(last[k])]];
      const int nb = band_end - c;  // block k and its band
      const int m = nb + theta_dim;
      A.resize(t, m);
      for (int i = 0; i < t; ++i) {
        for (int j = 0; j < t; ++j) A(i, j) = HF(c + std::min(i, j), c + std::max(i, j));
      }
      A.block(0, t, t, nb - t) = HF.block(c, c + t, t, nb - t);
      A.rightCols(theta_dim) = HF.block(c, hf_eta_dim, t, theta_dim);
      R.resize(t, m);
      done.assign(static_cast<std::size_t>(t), 0);
      int r = 0;
      for (; r < t; ++r) {
        int pivot = -1;
        double best = 0.0;
        for (int i = 0; i < t; ++i) {
          if (done[static_cast<std::size_t>(i)] || !(own[c + i] > 0.0)) continue;
          const double ratio = A(i, i) / own[c + i];
          if (ratio > best) {
            best = ratio;
            pivot = i;
          }
        }
        if (pivot < 0 || !(best > kFeaturePivotRelative)) break;
        R.row(r) = A.row(pivot) / std::sqrt(A(pivot, pivot));
        for (int i = 0; i < t; ++i) {
          if (done[static_cast<std::size_t>(i)]) R(r, i) = 0.0;  // eliminated: exactly 0
        }
        done[static_cast<std::size_t>(pivot)] = 1;
        for (int i = 0; i < t; ++i) {
          if (!done[static_cast<std::size_t>(i)]) A.row(i).noalias() -= R(r, i) * R.row(r);
        }
      }
      if (r == 0) continue;
      const auto Rk = R.topRows(r);
      const int nrest = nb - t;
      if (nrest > 0) {
        HF.block(c + t, c + t, nrest, nrest).triangularView<Eigen::Upper>() -=
            Rk.middleCols(t, nrest).transpose() * Rk.middleCols(t, nrest);
        HF.block(c + t, hf_eta_dim, nrest, theta_dim).noalias() -=
            Rk.middleCols(t, nrest).transpose() * Rk.rightCols(theta_dim);
        for (int j = static_cast<int>(k) + 1; j <= last[k]; ++j) {
          last[static_cast<std::size_t>(j)] = std::max(last[static_cast<std::size_t>(j)], last[k]);
        }
      }
      HF.block(hf_eta_dim, hf_eta_dim, theta_dim, theta_dim).noalias() -=
          Rk.rightCols(theta_dim).transpose() * Rk.rightCols(theta_dim);
      RowBlock rb;
      for (int j = static_cast<int>(k); j <= last[k]; ++j) rb.blocks.push_back(hf_eta[static_cast<std::size_t>(j)]);
      rb.J = Rk.leftCols(nb);
      rb.T = Rk.rightCols(theta_dim);
      row_blocks.push_back(std::move(rb));
    }
    lambda_all += HF.block(hf_eta_dim, hf_eta_dim, theta_dim, theta_dim).selfadjointView<Eigen::Upper>();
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
  const std::vector<int>& first_column = L.first;  // η blocks: first coordinate in η
  const std::vector<int>& tangent_of = L.tangent;
  Eigen::VectorXd column_norm = Eigen::VectorXd::Zero(eta_dim);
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
  std::vector<std::vector<RowBlock>> bucket(static_cast<std::size_t>(eta_blocks));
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
  for (std::size_t i = 0; i < static_cast<std::size_t>(eta_blocks); ++i) {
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

  int sensor_first = 0;
  int theta_block = theta_begin;
  for (const auto& [sensor, blocks] : L.calibration) {
    SensorObservability s;
    s.result.sensor = sensor;
    s.result.blocks = blocks;
    int n = 0;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      s.offsets.push_back(n);
      s.sizes.push_back(L.tangent[static_cast<std::size_t>(theta_block++)]);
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
      const double info = L.prior_information[sensor_first + i];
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
      const bool held = !(value >= L.hold_below);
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
  // The held directions' parts in this block (scaled coordinates), those that are a real share
  // of their direction (a unit vector): a held direction that lies almost wholly in the other
  // blocks is held there. Counting its rounding-level leak here too (1e-4 of a lever-arm
  // direction in a 1-D time offset) held a whole 1-D block every window, however well observed.
  std::vector<Eigen::VectorXd> parts;
  for (int i = 0; i < n; ++i) {
    if (!r.held[i]) continue;
    Eigen::VectorXd part(size);
    for (int k = 0; k < size; ++k) part[k] = r.directions[static_cast<std::size_t>(i) * n + first + k];
    if (part.norm() >= kHeldPartMin) parts.push_back(part);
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
