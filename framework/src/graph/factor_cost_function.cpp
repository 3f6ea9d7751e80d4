#include "graph/factor_cost_function.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

namespace vilog::kernel {
namespace {

// "factor (modality 'V', keyframe 12, blocks [nav/12/pose, feat/cam0/3])", for messages.
std::string describe(const Factor& factor) {
  std::ostringstream out;
  out << "factor (modality '" << factor.modality() << "', keyframe " << factor.keyframe()
      << ", blocks [";
  for (std::size_t i = 0; i < factor.blocks().size(); ++i) {
    out << (i ? ", " : "") << factor.blocks()[i];
  }
  out << "])";
  return out.str();
}

const BlockInfo& infoOrThrow(const Factor& factor, const StateRegistry& registry,
                             const std::string& name) {
  const BlockInfo* info = registry.info(name);
  if (info == nullptr) {
    throw std::invalid_argument("unknown state block '" + name + "' in " + describe(factor));
  }
  return *info;
}

bool allFinite(const double* values, int n) {
  return std::all_of(values, values + n, [](double v) { return std::isfinite(v); });
}

// Factor::evaluate with every output poisoned first and checked after: false unless the
// factor succeeded and wrote finite values into every requested output.
bool evaluateChecked(const Factor& factor, double const* const* parameters,
                     const int* block_sizes, std::size_t blocks, double* residuals,
                     double** jacobians) {
  constexpr double kPoison = std::numeric_limits<double>::quiet_NaN();
  const int rows = factor.residualDim();
  std::fill(residuals, residuals + rows, kPoison);
  if (jacobians != nullptr) {
    for (std::size_t i = 0; i < blocks; ++i) {
      if (jacobians[i] != nullptr) {
        std::fill(jacobians[i], jacobians[i] + rows * block_sizes[i], kPoison);
      }
    }
  }
  if (!factor.evaluate(parameters, residuals, jacobians)) return false;
  if (!allFinite(residuals, rows)) return false;
  if (jacobians != nullptr) {
    for (std::size_t i = 0; i < blocks; ++i) {
      if (jacobians[i] != nullptr && !allFinite(jacobians[i], rows * block_sizes[i])) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace

FactorCostFunction::FactorCostFunction(std::shared_ptr<const Factor> factor,
                                       const StateRegistry& registry)
    : factor_(std::move(factor)) {
  if (!factor_) throw std::invalid_argument("FactorCostFunction: null factor");
  if (factor_->residualDim() < 1) {
    throw std::invalid_argument("residual dimension " + std::to_string(factor_->residualDim()) +
                                " < 1 in " + describe(*factor_));
  }
  if (factor_->blocks().empty()) {
    throw std::invalid_argument("no state blocks in " + describe(*factor_));
  }
  std::set<std::string> seen;
  for (const std::string& name : factor_->blocks()) {
    if (!seen.insert(name).second) {
      throw std::invalid_argument("state block '" + name + "' named twice in " +
                                  describe(*factor_));
    }
    mutable_parameter_block_sizes()->push_back(infoOrThrow(*factor_, registry, name).ambient_size);
  }
  set_num_residuals(factor_->residualDim());
}

bool FactorCostFunction::Evaluate(double const* const* parameters, double* residuals,
                                  double** jacobians) const {
  bool ok = false;
  try {
    const std::vector<int32_t>& sizes = parameter_block_sizes();
    ok = evaluateChecked(*factor_, parameters, sizes.data(), sizes.size(), residuals, jacobians);
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(error_mutex_);
    if (!evaluation_error_) evaluation_error_ = e.what();
  } catch (...) {
    std::lock_guard<std::mutex> lock(error_mutex_);
    if (!evaluation_error_) evaluation_error_ = "unknown exception";
  }
  if (!ok) ++failed_evaluations_;
  return ok;
}

std::optional<std::string> FactorCostFunction::evaluationError() const {
  std::lock_guard<std::mutex> lock(error_mutex_);
  return evaluation_error_;
}

std::vector<double*> gatherParameterBlocks(const Factor& factor, StateRegistry& registry) {
  std::vector<double*> blocks;
  blocks.reserve(factor.blocks().size());
  for (const std::string& name : factor.blocks()) {
    double* values = registry.find(name);
    if (values == nullptr) {
      throw std::invalid_argument("unknown state block '" + name + "' in " + describe(factor));
    }
    blocks.push_back(values);
  }
  return blocks;
}

bool evaluateFactor(const Factor& factor, const StateRegistry& registry, double* residuals,
                    double** jacobians) {
  std::vector<const double*> parameters;
  std::vector<int> sizes;
  parameters.reserve(factor.blocks().size());
  sizes.reserve(factor.blocks().size());
  for (const std::string& name : factor.blocks()) {
    sizes.push_back(infoOrThrow(factor, registry, name).ambient_size);
    parameters.push_back(registry.find(name));
  }
  return evaluateChecked(factor, parameters.data(), sizes.data(), sizes.size(), residuals,
                         jacobians);
}

bool evaluateFactor(const Factor& factor, const double* const* parameters,
                    const int* ambient_sizes, double* residuals, double** jacobians) {
  return evaluateChecked(factor, parameters, ambient_sizes, factor.blocks().size(), residuals,
                         jacobians);
}

double squaredWhitenedResidual(const Factor& factor, const StateRegistry& registry) {
  std::vector<double> residuals(static_cast<std::size_t>(std::max(factor.residualDim(), 0)));
  if (residuals.empty() || !evaluateFactor(factor, registry, residuals.data(), nullptr)) {
    return std::numeric_limits<double>::infinity();
  }
  double d = 0.0;
  for (double e : residuals) d += e * e;
  return d;
}

}  // namespace vilog::kernel
