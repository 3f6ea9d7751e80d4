#include "vilog/conformance/factor_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <set>
#include <sstream>
#include <vector>

#include <ceres/gradient_checker.h>
#include <ceres/numeric_diff_options.h>

#include "graph/factor_cost_function.h"

namespace vilog::conformance {
namespace {

constexpr int kGuard = 4;           // entries after each buffer that must stay untouched
constexpr double kGuardValue = -7.25e301;
// What the outputs are poisoned with before the full call: a quiet NaN with a payload of its own,
// so that an entry the factor left alone (these very bits) is told from one it wrote NaN or
// infinity into.
constexpr std::uint64_t kUnwrittenBits = 0x7ff8'0000'dead'beefull;

double unwrittenValue() {
  double v;
  std::memcpy(&v, &kUnwrittenBits, sizeof(v));
  return v;
}

bool isUnwritten(double v) { return std::memcmp(&v, &kUnwrittenBits, sizeof(v)) == 0; }

// Residual and Jacobian buffers of one evaluate() call, each with guard entries at its end.
struct Buffers {
  Buffers(int residual_dim, const std::vector<int>& ambient_sizes, double fill)
      : dim(residual_dim), residuals(residual_dim + kGuard, kGuardValue) {
    std::fill(residuals.begin(), residuals.begin() + dim, fill);
    for (int size : ambient_sizes) {
      std::vector<double> j(static_cast<std::size_t>(dim * size + kGuard), kGuardValue);
      std::fill(j.begin(), j.begin() + dim * size, fill);
      jacobians.push_back(std::move(j));
    }
  }
  // The pointer array: block i's buffer when `requested(i)`, else null.
  template <class Requested>
  std::vector<double*> pointers(Requested requested) {
    std::vector<double*> p;
    for (std::size_t i = 0; i < jacobians.size(); ++i) {
      p.push_back(requested(i) ? jacobians[i].data() : nullptr);
    }
    return p;
  }
  int dim;
  std::vector<double> residuals;
  std::vector<std::vector<double>> jacobians;
};

std::string number(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

}  // namespace

Report checkFactor(const Factor& factor, kernel::StateRegistryImpl& registry,
                   const FactorCheckOptions& options) {
  Report report;
  const std::string& p = options.name_prefix;
  const std::vector<std::string>& names = factor.blocks();
  const int dim = factor.residualDim();
  const char* later[] = {".residual_dim", ".outputs_written", ".finite", ".same_residual",
                         ".zero_residual", ".jacobians"};

  // Blocks.
  std::vector<std::string> block_problems;
  if (dim < 1) block_problems.push_back("residualDim() is " + std::to_string(dim) + ", not >= 1");
  if (names.empty()) block_problems.push_back("the factor names no block");
  std::set<std::string> seen;
  std::vector<int> ambient_sizes;
  for (const std::string& name : names) {
    if (!seen.insert(name).second) block_problems.push_back("block '" + name + "' is named twice");
    const BlockInfo* info = registry.info(name);
    if (info == nullptr) {
      block_problems.push_back("block '" + name + "' is not in the registry");
      continue;
    }
    if (info->status == BlockStatus::kMarginalized) {
      block_problems.push_back("block '" + name + "' is marginalised");
    }
    ambient_sizes.push_back(info->ambient_size);
  }
  if (!block_problems.empty()) {
    report.fail(p + ".blocks", block_problems[0], block_problems);
    for (const char* name : later) report.skip(p + name, "the factor's blocks are not usable");
    return report;
  }
  std::string block_text;
  for (std::size_t i = 0; i < names.size(); ++i) {
    block_text += (i > 0 ? ", " : "") + names[i] + " (" + std::to_string(ambient_sizes[i]) + ")";
  }
  report.pass(p + ".blocks", std::to_string(names.size()) + " block(s): " + block_text);
  const std::vector<double*> parameters = kernel::gatherParameterBlocks(factor, registry);
  const std::size_t n = names.size();
  auto all = [](std::size_t) { return true; };

  // One full call on poisoned buffers.
  Buffers full(dim, ambient_sizes, unwrittenValue());
  bool full_ok = false;
  std::string full_error;
  try {
    std::vector<double*> jac = full.pointers(all);
    full_ok = factor.evaluate(parameters.data(), full.residuals.data(), jac.data());
    if (!full_ok) full_error = "evaluate() returned false at the given point";
  } catch (const std::exception& e) {
    full_error = std::string("evaluate() threw: ") + e.what();
  }

  // Dimension and guards.
  bool out_of_bounds = false;
  {
    std::vector<std::string> problems;
    if (options.expected_residual_dim && *options.expected_residual_dim != dim) {
      problems.push_back("residualDim() is " + std::to_string(dim) + ", expected " +
                         std::to_string(*options.expected_residual_dim));
    }
    for (int g = 0; g < kGuard; ++g) {
      if (std::memcmp(&full.residuals[dim + g], &kGuardValue, sizeof(double)) != 0) {
        problems.push_back("evaluate() wrote residual entry " + std::to_string(dim + g) +
                           " beyond residualDim() = " + std::to_string(dim));
        break;
      }
    }
    for (std::size_t b = 0; b < n; ++b) {
      const int size = dim * ambient_sizes[b];
      for (int g = 0; g < kGuard; ++g) {
        if (std::memcmp(&full.jacobians[b][size + g], &kGuardValue, sizeof(double)) != 0) {
          problems.push_back("evaluate() wrote beyond the " + std::to_string(dim) + " x " +
                             std::to_string(ambient_sizes[b]) + " Jacobian of '" + names[b] + "'");
          break;
        }
      }
    }
    out_of_bounds = problems.size() > (options.expected_residual_dim && *options.expected_residual_dim != dim ? 1u : 0u);
    if (problems.empty()) {
      report.pass(p + ".residual_dim",
                  "residualDim() = " + std::to_string(dim) +
                      (options.expected_residual_dim ? " as expected" : "") +
                      "; evaluate() writes within the residual and Jacobian buffers");
    } else {
      report.fail(p + ".residual_dim", problems[0], problems);
    }
  }

  // Every output written, and finite.
  if (!full_ok) {
    report.fail(p + ".outputs_written", full_error);
    report.fail(p + ".finite", full_error);
  } else {
    std::vector<std::string> unwritten;
    std::vector<std::string> not_finite;
    auto judge = [&](double v, const std::string& what) {
      if (isUnwritten(v)) {
        unwritten.push_back(what + " was left unwritten");
      } else if (!std::isfinite(v)) {
        not_finite.push_back(what + " is " + number(v));
      }
    };
    for (int i = 0; i < dim; ++i) judge(full.residuals[i], "residual e[" + std::to_string(i) + "]");
    for (std::size_t b = 0; b < n; ++b) {
      const int cols = ambient_sizes[b];
      for (int r = 0; r < dim; ++r) {
        for (int c = 0; c < cols; ++c) {
          judge(full.jacobians[b][r * cols + c], "Jacobian of '" + names[b] + "' entry (" +
                                                     std::to_string(r) + ", " + std::to_string(c) + ")");
        }
      }
    }
    if (unwritten.empty()) {
      report.pass(p + ".outputs_written",
                  "every residual and Jacobian entry is overwritten (buffers poisoned first)");
    } else {
      report.fail(p + ".outputs_written", std::to_string(unwritten.size()) +
                                              " output(s) not written; first: " + unwritten[0],
                  unwritten);
    }
    if (not_finite.empty()) {
      report.pass(p + ".finite", "every residual and Jacobian entry written is finite");
    } else {
      report.fail(p + ".finite", std::to_string(not_finite.size()) +
                                     " output(s) not finite; first: " + not_finite[0],
                  not_finite);
    }
  }

  // The same residual without Jacobians and with each block's Jacobian alone.
  if (!full_ok) {
    report.skip(p + ".same_residual", "the full evaluation failed");
  } else {
    std::vector<std::string> problems;
    auto compare = [&](const std::vector<double>& e, const std::string& call) {
      double worst = 0.0;
      for (int i = 0; i < dim; ++i) {
        const double diff = std::fabs(e[i] - full.residuals[i]) / std::max(1.0, std::fabs(full.residuals[i]));
        worst = std::isnan(diff) ? std::numeric_limits<double>::infinity() : std::max(worst, diff);
      }
      if (worst > options.same_residual_tolerance) {
        problems.push_back(call + ": the residual differs from the one with every Jacobian (by " +
                           number(worst) + " relative)");
      }
    };
    try {
      Buffers plain(dim, ambient_sizes, std::numeric_limits<double>::quiet_NaN());
      if (!factor.evaluate(parameters.data(), plain.residuals.data(), nullptr)) {
        problems.push_back("evaluate() without Jacobians returned false");
      } else {
        compare(plain.residuals, "without Jacobians");
      }
      for (std::size_t b = 0; b < n && n > 1; ++b) {
        Buffers one(dim, ambient_sizes, std::numeric_limits<double>::quiet_NaN());
        std::vector<double*> jac = one.pointers([b](std::size_t i) { return i == b; });
        const std::string call = "with only the Jacobian of '" + names[b] + "'";
        if (!factor.evaluate(parameters.data(), one.residuals.data(), jac.data())) {
          problems.push_back(call + ": evaluate() returned false");
          continue;
        }
        compare(one.residuals, call);
        const int size = dim * ambient_sizes[b];
        for (int k = 0; k < size; ++k) {
          if (std::memcmp(&one.jacobians[b][k], &full.jacobians[b][k], sizeof(double)) != 0) {
            problems.push_back(call + ": that Jacobian differs from the full call's at entry " +
                               std::to_string(k));
            break;
          }
        }
      }
    } catch (const std::exception& e) {
      problems.push_back(std::string("evaluate() threw: ") + e.what());
    }
    if (problems.empty()) {
      report.pass(p + ".same_residual",
                  "the same residual without Jacobians" +
                      std::string(n > 1 ? " and with each block's Jacobian requested alone" : ""));
    } else {
      report.fail(p + ".same_residual", problems[0], problems);
    }
  }

  // Zero residual at the consistent point.
  if (!options.expect_zero_residual) {
    report.skip(p + ".zero_residual", "the caller gave no consistent point");
  } else if (!full_ok) {
    report.fail(p + ".zero_residual", full_error);
  } else {
    double worst = 0.0;
    int worst_i = 0;
    for (int i = 0; i < dim; ++i) {
      const double a = std::isfinite(full.residuals[i]) ? std::fabs(full.residuals[i])
                                                        : std::numeric_limits<double>::infinity();
      if (a > worst) {
        worst = a;
        worst_i = i;
      }
    }
    if (worst <= options.zero_residual_tolerance) {
      report.pass(p + ".zero_residual", "max |e_i| = " + number(worst) + " <= " +
                                            number(options.zero_residual_tolerance) +
                                            " at the consistent point");
    } else {
      report.fail(p + ".zero_residual", "e[" + std::to_string(worst_i) + "] = " +
                                            number(full.residuals[worst_i]) +
                                            " at the consistent point (tolerance " +
                                            number(options.zero_residual_tolerance) + ")");
    }
  }

  // Jacobians against central differences on the manifolds. Ceres' buffers have no guard
  // entries: a factor that writes beyond its outputs would corrupt memory there.
  if (out_of_bounds) {
    report.skip(p + ".jacobians", "evaluate() writes beyond its output buffers (see " + p +
                                      ".residual_dim); not run on Ceres' buffers");
    return report;
  }
  try {
    // Non-owning: the caller owns the factor for the whole call.
    const std::shared_ptr<const Factor> alias(std::shared_ptr<const Factor>(), &factor);
    const kernel::FactorCostFunction cost(alias, registry);
    std::vector<const ceres::Manifold*> manifolds;
    for (const std::string& name : names) manifolds.push_back(registry.manifold(name));
    ceres::NumericDiffOptions diff_options;
    diff_options.relative_step_size = options.relative_step_size;
    // GradientChecker differentiates by Ridders' method, from an initial step of this times
    // |x| halved down: Ceres' default 1e-2 starts so far out on a strongly nonlinear factor
    // (a reprojection of a point 5 m away: 3 cm and 0.3 rad steps) that the extrapolation
    // misses by percents; 1e-3 agrees to 1e-10 there and on the other factors.
    diff_options.ridders_relative_initial_step_size = options.ridders_relative_initial_step_size;
    const ceres::GradientChecker checker(&cost, &manifolds, diff_options);
    ceres::GradientChecker::ProbeResults results;
    bool ok = checker.Probe(parameters.data(), options.jacobian_relative_precision, &results);
    // GradientChecker judges each entry relative to itself, so an entry that is zero by
    // structure (1e-12 of round-off next to entries of 1e4 in the same row) fails it. Re-judged
    // against the row's scale: |J − J_num| <= precision · max(|J_num|, largest |J_num| of the
    // residual's row over all blocks). A wrong Jacobian is wrong at the row's scale and still fails.
    double worst_scaled = 0.0;
    if (!ok && results.return_value &&
        results.local_jacobians.size() == results.local_numeric_jacobians.size()) {
      const std::size_t blocks = results.local_jacobians.size();
      const Eigen::Index rows = blocks == 0 ? 0 : results.local_numeric_jacobians[0].rows();
      for (Eigen::Index r = 0; r < rows; ++r) {
        double row_scale = 0.0;
        for (const auto& J : results.local_numeric_jacobians) {
          if (J.cols() > 0) row_scale = std::max(row_scale, J.row(r).cwiseAbs().maxCoeff());
        }
        for (std::size_t b = 0; b < blocks; ++b) {
          const auto& A = results.local_jacobians[b];
          const auto& N = results.local_numeric_jacobians[b];
          for (Eigen::Index c = 0; c < N.cols(); ++c) {
            const double scale = std::max({std::fabs(N(r, c)), row_scale, 1e-300});
            worst_scaled = std::max(worst_scaled, std::fabs(A(r, c) - N(r, c)) / scale);
          }
        }
      }
      if (worst_scaled <= options.jacobian_relative_precision) ok = true;
    }
    if (ok && worst_scaled > 0.0) {
      report.pass(p + ".jacobians", "agree with central differences in the tangent space "
                                    "(max error " + number(worst_scaled) +
                                    " relative to each residual row's scale <= " +
                                    number(options.jacobian_relative_precision) +
                                    "; entries that are zero by structure carry round-off)");
    } else if (ok) {
      report.pass(p + ".jacobians", "agree with central differences in the tangent space "
                                    "(max relative error " +
                                        number(results.maximum_relative_error) + " <= " +
                                        number(options.jacobian_relative_precision) + ")");
    } else {
      std::vector<std::string> lines;
      std::istringstream log(results.error_log);
      for (std::string line; std::getline(log, line) && lines.size() < 60;) {
        if (!line.empty()) lines.push_back(line);
      }
      std::string why = !results.return_value ? std::string("the evaluation failed")
                                              : "max relative error " +
                                                    number(results.maximum_relative_error) + " > " +
                                                    number(options.jacobian_relative_precision);
      if (const auto error = cost.evaluationError()) why += " (" + *error + ")";
      report.fail(p + ".jacobians",
                  "differ from central differences in the tangent space: " + why, lines);
    }
  } catch (const std::exception& e) {
    report.fail(p + ".jacobians", std::string("the gradient check threw: ") + e.what());
  }
  return report;
}

}  // namespace vilog::conformance
