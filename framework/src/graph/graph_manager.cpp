#include "graph/graph_manager.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>

#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <Eigen/Eigenvalues>
#include <spdlog/spdlog.h>

#include "graph/calibration_observability.h"
#include "graph/factor_cost_function.h"
#include "graph/graph_batches.h"
#include "graph/linear_system.h"
#include "graph/topology.h"
#include "plugin_host/plugin_call.h"
#include "state/held_directions_manifold.h"
#include "state/problem_options.h"
#include "state/state_registry.h"
#include "vilog/parameters.h"
#include "vilog/services/imu_propagation.h"
#include "vilog/so3.h"
#include "vilog/state_names.h"

namespace vilog::kernel {
namespace {

constexpr const char* kKernelOwner = "kernel";

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

std::string sensorPath(const std::string& name) { return "sensors." + name; }

}  // namespace

GraphManager::GraphManager(StateRegistryImpl& states, const ServiceRegistry& services,
                           GraphOptions options, std::shared_ptr<ElasticPolicy> policy,
                           const Logger* log)
    : states_(states),
      services_(services),
      options_(std::move(options)),
      policy_(std::move(policy)),
      log_(log),
      judged_loss_(std::make_unique<ceres::LossFunctionWrapper>(nullptr, ceres::DO_NOT_TAKE_OWNERSHIP)),
      problem_(std::make_unique<ceres::Problem>(windowProblemOptions())) {
  if (options_.first_stage_huber > 0.0) {
    first_stage_loss_ = std::make_unique<ceres::HuberLoss>(options_.first_stage_huber);
  }
}

GraphManager::~GraphManager() = default;

ceres::Problem& GraphManager::problem() { return *problem_; }

void GraphManager::warn(const std::string& message) const {
  if (log_ != nullptr) {
    log_->warn(message);
  } else {
    spdlog::warn("[graph] {}", message);
  }
}

void GraphManager::debug(const std::string& message) const {
  if (log_ != nullptr) {
    log_->debug(message);
  } else {
    spdlog::debug("[graph] {}", message);
  }
}

void GraphManager::addSensor(const std::string& name, std::shared_ptr<SensorPlugin> plugin) {
  if (!plugin) throw std::invalid_argument("graph manager: null sensor '" + name + "'");
  const Modality letter =
      callPlugin(sensorPath(name), "modality()", [&] { return plugin->modality(); });
  sensors_.push_back(Sensor{name, std::move(plugin), letter, MeasurementPeriod{}});
}

void GraphManager::fail(const std::string& sensor, Modality modality, const std::string& reason) {
  if (failed_.insert(sensor).second) {
    if (log_ != nullptr) {
      log_->error("sensor '" + sensor + "' failed in window " + std::to_string(window_index_) +
                  ": " + reason);
    } else {
      spdlog::error("[graph] sensor '{}' failed in window {}: {}", sensor, window_index_, reason);
    }
  }
  if (std::find(failed_modalities_.begin(), failed_modalities_.end(), modality) ==
      failed_modalities_.end()) {
    failed_modalities_.push_back(modality);
  }
}

void GraphManager::markFailed(const std::string& sensor, const std::string& reason) {
  for (const Sensor& s : sensors_) {
    if (s.name == sensor) {
      fail(s.name, s.modality, reason);
      return;
    }
  }
  warn("markFailed: unknown sensor '" + sensor + "'");
}

template <class Call>
void GraphManager::callEachSensor(const char* what, Call&& call) {
  for (const Sensor& s : sensors_) {
    if (failed_.count(s.name)) continue;
    try {
      callPlugin(sensorPath(s.name), what, [&] { call(*s.plugin); });
    } catch (const std::exception& e) {
      fail(s.name, s.modality, e.what());
    }
  }
}

// --- keyframes ---

void GraphManager::notifyKeyframe(const KeyframeInfo& info) {
  callEachSensor("onKeyframe()", [&](SensorPlugin& plugin) { plugin.onKeyframe(info); });
}

KeyframeId GraphManager::createKeyframe(Timestamp t) {
  const std::shared_ptr<ImuPropagation> propagation = services_.get<ImuPropagation>();
  if (!propagation) return kNoKeyframe;
  NavSample sample;
  bool ok = false;
  try {
    ok = callPlugin("imu_propagation", "navStateAt()",
                    [&] { return propagation->navStateAt(t, sample); });
  } catch (const std::exception& e) {
    warn(std::string("IMU propagation failed at ") + formatSeconds(t) + ": " + e.what());
    return kNoKeyframe;
  }
  if (!ok) return kNoKeyframe;
  double pose[state_names::kPoseSize];
  Pose T_w_b(sample.T_w_b.p, sample.T_w_b.q.normalized());
  T_w_b.toArray(pose);
  double speed_bias[state_names::kSpeedBiasSize];
  for (int i = 0; i < 3; ++i) {
    speed_bias[i] = sample.v_w[i];
    speed_bias[3 + i] = sample.bias_accel[i];
    speed_bias[6 + i] = sample.bias_gyro[i];
  }
  for (double v : pose) {
    if (!std::isfinite(v)) return kNoKeyframe;
  }
  for (double v : speed_bias) {
    if (!std::isfinite(v)) return kNoKeyframe;
  }
  const KeyframeInfo info = keyframes_.add(t);
  states_.create(state_names::navPose(info.id), ManifoldKind::kPose, 0, pose, kKernelOwner,
                 info.id);
  states_.create(state_names::navSpeedBias(info.id), ManifoldKind::kEuclidean,
                 state_names::kSpeedBiasSize, speed_bias, kKernelOwner, info.id);
  notifyKeyframe(info);
  return info.id;
}

KeyframeId GraphManager::requestNavState(Timestamp t, Timestamp tolerance) {
  if (tolerance < 0) tolerance = 0;
  if (const auto near = keyframes_.nearest(t, tolerance)) return near->id;
  if (!keyframes_.empty() && t < keyframes_.oldest().stamp) return kNoKeyframe;
  return createKeyframe(t);
}

KeyframeId GraphManager::scheduleKeyframe(Timestamp stream_time) {
  if (keyframes_.empty()) return createKeyframe(stream_time);
  const KeyframeInfo newest = keyframes_.newest();
  if (stream_time <= newest.stamp) return kNoKeyframe;
  const Timestamp elapsed = stream_time - newest.stamp;
  if (elapsed < options_.keyframe.min_interval) return kNoKeyframe;
  if (elapsed >= options_.keyframe.max_interval) return createKeyframe(stream_time);
  if (options_.keyframe.min_translation_m <= 0.0 && options_.keyframe.min_rotation_rad <= 0.0) {
    return createKeyframe(stream_time);
  }
  if (last_motion_check_ > newest.stamp &&
      stream_time - last_motion_check_ < options_.keyframe.motion_check_interval) {
    return kNoKeyframe;
  }
  last_motion_check_ = stream_time;
  const std::shared_ptr<ImuPropagation> propagation = services_.get<ImuPropagation>();
  if (!propagation) return kNoKeyframe;
  NavSample sample;
  bool ok = false;
  try {
    ok = callPlugin("imu_propagation", "navStateAt()",
                    [&] { return propagation->navStateAt(stream_time, sample); });
  } catch (const std::exception& e) {
    warn(std::string("IMU propagation failed: ") + e.what());
    return kNoKeyframe;
  }
  if (!ok) return kNoKeyframe;
  const Pose T_w_k = Pose::fromArray(states_.find(state_names::navPose(newest.id)));
  const double translation = (sample.T_w_b.p - T_w_k.p).norm();
  const double rotation = so3::log(sample.T_w_b.q.normalized() * T_w_k.q.conjugate()).norm();
  if (translation >= options_.keyframe.min_translation_m ||
      rotation >= options_.keyframe.min_rotation_rad) {
    return createKeyframe(stream_time);
  }
  return kNoKeyframe;
}

bool GraphManager::hasPendingKeyframes() const {
  return keyframes_.created() > created_at_last_solve_ && !keyframes_.empty();
}

bool GraphManager::readyToSolve(Timestamp stream_time) {
  if (!hasPendingKeyframes()) return false;
  const Timestamp newest = keyframes_.newest().stamp;
  if (newest > stream_time) return false;
  for (const Sensor& s : sensors_) {
    if (failed_.count(s.name)) continue;
    Timestamp ready = kTimestampMax;
    try {
      ready = callPlugin(sensorPath(s.name), "readyUntil()", [&] { return s.plugin->readyUntil(); });
    } catch (const std::exception& e) {
      fail(s.name, s.modality, e.what());
      continue;
    }
    if (newest > ready) return false;
  }
  return true;
}

bool GraphManager::readyToSolveBefore(Timestamp next_stamp, Timestamp stream_time) {
  return next_stamp > stream_time && readyToSolve(stream_time);
}

// --- factors and blocks ---

FactorId GraphManager::addFactor(const std::string& owner, std::shared_ptr<const Factor> factor) {
  if (!factor) throw std::invalid_argument("graph manager: '" + owner + "' added a null factor");
  if (factors_.wasCulled(factor.get())) {
    warn("'" + owner + "' re-added a factor the policy culled (modality '" +
         std::string(1, factor->modality()) + "', keyframe " +
         std::to_string(factor->keyframe()) + "): refused, culling is sticky");
    return factors_.reserveInactive();
  }
  if (factor->keyframe() != kNoKeyframe && degraded_.count({factor->keyframe(), owner})) {
    debug("'" + owner + "' added a factor on keyframe " + std::to_string(factor->keyframe()) +
          ", where its frame was declared degraded: refused (a degraded frame stays degraded)");
    return factors_.reserveInactive();
  }
  for (const std::string& name : factor->blocks()) {
    const BlockInfo* info = states_.info(name);
    if (info == nullptr) {
      throw std::invalid_argument("'" + owner + "' added a factor on unknown block '" + name +
                                  "'");
    }
    if (info->status == BlockStatus::kMarginalized) {
      throw std::invalid_argument("'" + owner + "' added a factor on marginalised block '" +
                                  name + "'");
    }
  }
  auto cost = std::make_unique<FactorCostFunction>(factor, states_);
  const std::vector<double*> parameters = gatherParameterBlocks(*factor, states_);
  for (const std::string& name : factor->blocks()) registerBlock(name);
  // The policy judges every modality but the IMU and the priors: those get the first stage's
  // robust loss (switched off for the second stage).
  const bool judged = factor->modality() != modality::kImu && factor->modality() != modality::kPrior;
  ceres::ResidualBlockId residual = problem_->AddResidualBlock(
      cost.release(), judged ? judged_loss_.get() : nullptr, parameters);
  return factors_.add(std::move(factor), owner, residual);
}

void GraphManager::retireFactor(const std::string& owner, FactorId id) {
  const FactorEntry* entry = factors_.find(id);
  if (entry == nullptr) return;  // already culled, retired or marginalised
  if (entry->owner != owner) {
    warn("'" + owner + "' tried to retire factor " + std::to_string(id) + " of '" + entry->owner +
         "': ignored");
    return;
  }
  removeActiveFactor(id, FactorExit::kRetired);
}

void GraphManager::removeActiveFactor(FactorId id, FactorExit why) {
  const FactorEntry* entry = factors_.find(id);
  if (entry == nullptr) return;
  problem_->RemoveResidualBlock(entry->residual_block);
  factors_.remove(id, why);
}

void GraphManager::registerBlock(const std::string& name) {
  if (in_problem_.insert(name).second) states_.registerOn(name, *problem_);
}

void GraphManager::removeBlock(const std::string& name) {
  const BlockInfo* info = states_.info(name);
  if (info == nullptr) return;
  if (in_problem_.erase(name)) problem_->RemoveParameterBlock(states_.find(name));
  states_.markMarginalized(name);
  states_.remove(name);
}

void GraphManager::reapplyStatus() {
  for (const std::string& name : in_problem_) states_.registerOn(name, *problem_);
}

std::vector<FactorId> GraphManager::priorIds() const {
  std::vector<FactorId> ids;
  for (const auto& [id, entry] : factors_.active()) {
    if (entry.owner == kKernelOwner &&
        dynamic_cast<const MarginalizationPrior*>(entry.factor.get()) != nullptr) {
      ids.push_back(id);
    }
  }
  return ids;
}

std::shared_ptr<const MarginalizationPrior> GraphManager::prior() const {
  const std::vector<FactorId> ids = priorIds();
  if (ids.empty()) return nullptr;
  return std::dynamic_pointer_cast<const MarginalizationPrior>(factors_.find(ids.back())->factor);
}

// --- the solve ---

bool GraphManager::runSolver(int iterations) {
  if (iterations <= 0 || problem_->NumResidualBlocks() == 0) return false;
  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  bool has_features = false;
  for (const std::string& name : in_problem_) {
    if (startsWith(name, "feat/")) {
      has_features = true;
      break;
    }
  }
  // Sparse Cholesky when Ceres has a sparse library (the window's Jacobian is block-banded:
  // dense normal equations cost O(n³) of the whole window per iteration); Schur elimination of
  // the features when there are any.
  const bool sparse = ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) ||
                      ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE);
  if (has_features) {
    solver.linear_solver_type = sparse ? ceres::SPARSE_SCHUR : ceres::DENSE_SCHUR;
  } else {
    solver.linear_solver_type = sparse ? ceres::SPARSE_NORMAL_CHOLESKY : ceres::DENSE_QR;
  }
  if (!ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) && sparse) {
    solver.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  }
  solver.max_num_iterations = iterations;
  // Ceres' default first radius (1e4) damps the directions only the weak factors see (the
  // IMU factors carry ~1e6 times the information of a GNSS fix): the first steps are so small
  // that the function tolerance stops the solve far from the optimum, and the policy then
  // judges fixes against an unconverged window (urban IG 600 s: 72 clean fixes culled at 1e4,
  // 23 at 1e6), or the solve creeps to the iteration cap (1e6: 44 capped windows in 200 s,
  // 1e9: none; 1200 s run 180x -> 255x real time). Each window starts near its optimum (the
  // previous estimate plus propagation), so near-Gauss-Newton steps are right; 1e12 lets the
  // first steps run along the gauge of the static start (yaw 5 deg off, ARE 0.40 deg).
  solver.initial_trust_region_radius = options_.initial_trust_region_radius;
  solver.num_threads = options_.threads;
  solver.function_tolerance = options_.function_tolerance;
  solver.gradient_tolerance = options_.gradient_tolerance;
  solver.parameter_tolerance = options_.parameter_tolerance;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, problem_.get(), &summary);
  if (summary.termination_type == ceres::FAILURE) {
    warn("window " + std::to_string(window_index_) + ": solver failed: " + summary.message);
  }
  return summary.termination_type == ceres::CONVERGENCE;
}

int GraphManager::cull(WindowRecord& record, double& largest_judged_d2) {
  largest_judged_d2 = 0.0;
  int removed = 0;
  if (!policy_) {
    for (const auto& [id, entry] : factors_.active()) {
      const Modality m = entry.factor->modality();
      if (m == modality::kImu || m == modality::kPrior) continue;
      try {
        largest_judged_d2 = std::max(largest_judged_d2, squaredWhitenedResidual(*entry.factor, states_));
      } catch (const std::exception&) {
        largest_judged_d2 = std::numeric_limits<double>::infinity();
      }
    }
    return 0;
  }
  std::vector<FactorResidual> input;
  input.reserve(factors_.active().size());
  for (const auto& [id, entry] : factors_.active()) {
    FactorResidual r;
    r.id = id;
    r.modality = entry.factor->modality();
    r.keyframe = entry.factor->keyframe();
    const auto kf = keyframes_.find(r.keyframe);
    r.stamp = kf ? kf->stamp : 0;
    r.dim = entry.factor->residualDim();
    r.sensor = entry.owner;
    if (r.keyframe != kNoKeyframe) {
      const FrameTally tally = factors_.frame(entry.owner, r.keyframe);
      r.frame_all = tally.all();
      r.frame_removed = tally.culled;
    }
    try {
      r.d2 = squaredWhitenedResidual(*entry.factor, states_);
    } catch (const std::exception&) {
      r.d2 = std::numeric_limits<double>::infinity();
    }
    input.push_back(r);
  }
  const PolicyWindow window{window_index_, keyframes_.oldest().stamp, keyframes_.newest().stamp};
  PolicyDecision decision;
  try {
    decision = callPlugin("policy", "decide()", [&] { return policy_->decide(input, window); });
  } catch (const std::exception& e) {
    warn("window " + std::to_string(window_index_) + ": the policy failed, nothing culled: " +
         e.what());
    largest_judged_d2 = std::numeric_limits<double>::infinity();  // unknown: solve on
    return 0;
  }
  std::map<FactorId, const FactorResidual*> judged;  // every active factor is in the input
  for (const FactorResidual& r : input) judged[r.id] = &r;
  for (FactorId id : decision.remove) {
    const FactorEntry* entry = factors_.find(id);
    if (entry == nullptr) {
      warn("the policy removed factor " + std::to_string(id) + ", which is not active: ignored");
      continue;
    }
    const Modality m = entry->factor->modality();
    if (m == modality::kImu || m == modality::kPrior) {
      warn("the policy removed factor " + std::to_string(id) + " of modality '" +
           std::string(1, m) + "': refused (IMU and prior factors are never culled)");
      continue;
    }
    const FactorResidual& r = *judged.at(id);
    debug("window " + std::to_string(window_index_) + ": culled factor " + std::to_string(id) +
          " of '" + entry->owner + "' (modality '" + std::string(1, m) + "', keyframe " +
          std::to_string(r.keyframe) + " at t = " + formatSeconds(r.stamp) + " s, D = " +
          formatParamNumber(r.d2) + ", dim " + std::to_string(r.dim) + ")");
    CulledFactor culled{id, entry->owner, m, r.keyframe, r.stamp, r.d2, r.dim, false, {}};
    for (const std::string& b : entry->factor->blocks()) {
      const BlockInfo* info = states_.info(b);
      const auto anchor = info != nullptr && info->anchor != kNoKeyframe ? keyframes_.find(info->anchor) : std::nullopt;
      culled.blocks.emplace_back(b, anchor ? std::optional<Timestamp>(anchor->stamp) : std::nullopt);
    }
    record.culled.push_back(std::move(culled));
    removeActiveFactor(id, FactorExit::kCulled);
    ++removed;
  }
  // Degraded frames: a pair without a sensor stands for every sensor of its modality with a
  // factor on the keyframe in the policy's input; each pair once, in (modality, keyframe, sensor)
  // order; a frame degraded in an earlier window is not reported again.
  std::set<DegradedPair> degraded;
  for (const DegradedPair& pair : decision.degraded) {
    if (!pair.sensor.empty()) {
      degraded.insert(pair);
      continue;
    }
    for (const FactorResidual& r : input) {
      if (r.modality == pair.modality && r.keyframe == pair.keyframe && r.sensor != kKernelOwner) {
        degraded.insert(DegradedPair{pair.modality, pair.keyframe, r.sensor});
      }
    }
  }
  for (const DegradedPair& pair : degraded) {
    if (pair.keyframe == kNoKeyframe || !keyframes_.find(pair.keyframe)) {
      warn("the policy declared a frame on keyframe " + std::to_string(pair.keyframe) +
           ", which is not in the window: ignored");
      continue;
    }
    if (!degraded_.insert({pair.keyframe, pair.sensor}).second) continue;
    record.degraded.push_back(pair);
    debug("window " + std::to_string(window_index_) + ": frame of '" + pair.sensor +
          "' (modality '" + std::string(1, pair.modality) + "') on keyframe " +
          std::to_string(pair.keyframe) + " declared degraded");
  }
  // A culled factor went with its frame when that frame is degraded (now or earlier).
  for (CulledFactor& c : record.culled) c.frame_degraded = degraded_.count({c.keyframe, c.sensor}) != 0;
  for (const FactorResidual& r : input) {
    if (r.modality == modality::kImu || r.modality == modality::kPrior) continue;
    if (factors_.find(r.id) != nullptr) largest_judged_d2 = std::max(largest_judged_d2, r.d2);
  }
  return removed;
}

void GraphManager::countFactors(std::map<Modality, int>& counts) const {
  counts.clear();
  for (const auto& [id, entry] : factors_.active()) ++counts[entry.factor->modality()];
}

void GraphManager::noteMeasurement(const std::string& sensor, Timestamp stamp) {
  for (Sensor& s : sensors_) {
    if (s.name == sensor) {
      s.period.add(stamp);
      return;
    }
  }
}

Timestamp GraphManager::expectedGap(const std::string& sensor) const {
  for (const Sensor& s : sensors_) {
    if (s.name != sensor) continue;
    Timestamp declared = 0;
    try {
      declared = callPlugin(sensorPath(s.name), "expectedGap()", [&] { return s.plugin->expectedGap(); });
    } catch (const std::exception&) {
      declared = 0;
    }
    if (declared > 0) return declared;
    return s.period.median() + s.period.median() / 2;
  }
  return 0;
}

std::string GraphManager::topologyOfNewest() const {
  if (keyframes_.empty()) return "";
  const Timestamp newest = keyframes_.newest().stamp;
  // Per sensor, the newest time of its surviving factors: a factor's keyframe, or else the
  // newest keyframe whose nav blocks it touches.
  std::map<std::string, Timestamp> latest;
  for (const auto& [id, entry] : factors_.active()) {
    if (entry.owner == kKernelOwner || entry.factor->modality() == modality::kPrior) continue;
    Timestamp at = std::numeric_limits<Timestamp>::min();
    if (entry.factor->keyframe() != kNoKeyframe) {
      if (const auto kf = keyframes_.find(entry.factor->keyframe())) at = kf->stamp;
    } else {
      for (const std::string& b : entry.factor->blocks()) {
        if (!startsWith(b, "nav/")) continue;
        const BlockInfo* info = states_.info(b);
        if (info == nullptr) continue;
        if (const auto kf = keyframes_.find(info->anchor)) at = std::max(at, kf->stamp);
      }
    }
    auto [it, inserted] = latest.emplace(entry.owner, at);
    if (!inserted) it->second = std::max(it->second, at);
  }
  std::set<Modality> active;
  for (const Sensor& s : sensors_) {
    if (failed_.count(s.name)) continue;
    const auto it = latest.find(s.name);
    if (it == latest.end() || it->second == std::numeric_limits<Timestamp>::min()) continue;
    if (it->second >= newest - expectedGap(s.name)) active.insert(s.modality);
  }
  return topologyString(active);
}

KeyframeEstimate GraphManager::estimateOf(const KeyframeInfo& info) const {
  KeyframeEstimate estimate;
  estimate.id = info.id;
  estimate.stamp = info.stamp;
  if (const double* pose = states_.find(state_names::navPose(info.id))) {
    estimate.T_w_b = Pose::fromArray(pose);
  }
  return estimate;
}

std::vector<KeyframeEstimate> GraphManager::windowEstimates() const {
  std::vector<KeyframeEstimate> out;
  for (const KeyframeInfo& k : keyframes_.all()) out.push_back(estimateOf(k));
  return out;
}

namespace {

// A per-keyframe camera offset `calib/<cam>/dt/<kf>`: exempt from the observability hold (each
// alone is weakly observed; its random walk carries it).
bool isPerKeyframeOffset(const std::string& name) {
  const std::size_t at = name.rfind("/dt/");
  return startsWith(name, "calib/") && at != std::string::npos && at + 4 < name.size() &&
         name.find_first_not_of("0123456789", at + 4) == std::string::npos;
}

}  // namespace

void GraphManager::computeObservability(WindowRecord& record) {
  record.calib_rank = -1;
  record.calib_min_eigenvalue = 0.0;
  observability_.clear();
  held_manifolds_.clear();
  ObservabilityProblem problem;
  problem.hold_below = options_.calibration_hold_below;
  std::set<std::string> theta;
  for (const std::string& name : in_problem_) {
    const BlockInfo* info = states_.info(name);
    if (info == nullptr || info->status != BlockStatus::kActive) continue;
    if (startsWith(name, "calib/") && !isPerKeyframeOffset(name)) {
      problem.calibration[info->owner].push_back(name);
      theta.insert(name);
    } else {
      problem.variables.push_back(name);
    }
  }
  if (theta.empty()) return;
  for (const auto& [id, entry] : factors_.active()) {
    const Factor* f = entry.factor.get();
    if (f->modality() != modality::kPrior) {
      problem.measurement_factors.push_back(f);
      continue;
    }
    if (entry.owner == kKernelOwner) continue;  // the marginalisation prior
    const bool only_calibration = std::all_of(f->blocks().begin(), f->blocks().end(),
                                              [&](const std::string& b) { return theta.count(b); });
    if (only_calibration) problem.prior_factors.push_back(f);
  }
  try {
    observability_ = computeCalibrationObservability(problem, states_);
  } catch (const std::exception& e) {
    warn("window " + std::to_string(window_index_) + ": calibration observability failed: " +
         e.what());
    observability_.clear();
    return;
  }
  record.calib_rank = 0;
  record.calib_min_eigenvalue = std::numeric_limits<double>::infinity();
  for (const SensorObservability& s : observability_) {
    const CalibrationObservability& r = s.result;
    record.calib_rank += r.rank;
    for (double v : r.eigenvalues) record.calib_min_eigenvalue = std::min(record.calib_min_eigenvalue, v);
    std::vector<double> held(r.held.begin(), r.held.end());
    record.calibration.push_back({r.sensor + ".calib_rank", {static_cast<double>(r.rank)}});
    record.calibration.push_back({r.sensor + ".calib_eigenvalues", r.eigenvalues});
    record.calibration.push_back({r.sensor + ".calib_held", held});
    record.calibration.push_back({r.sensor + ".calib_directions", r.directions});
    // Hold the directions the window cannot observe: per block, a manifold over the free
    // directions, or the block constant when nothing of it is free (still evaluated: the next
    // window's Λ_θ sees it, so motion releases it).
    for (std::size_t b = 0; b < r.blocks.size(); ++b) {
      const Eigen::MatrixXd free = freeBasisOfBlock(s, b);
      double* values = states_.find(r.blocks[b]);
      if (free.cols() == s.sizes[b]) continue;
      if (free.cols() == 0) {
        problem_->SetParameterBlockConstant(values);
        continue;
      }
      held_manifolds_.push_back(
          std::make_unique<HeldDirectionsManifold>(*states_.manifold(r.blocks[b]), free));
      problem_->SetManifold(values, held_manifolds_.back().get());
    }
  }
}

std::optional<CalibrationObservability> GraphManager::calibrationObservability(
    const std::string& sensor) const {
  for (const SensorObservability& s : observability_) {
    if (s.result.sensor == sensor) return s.result;
  }
  return std::nullopt;
}

void GraphManager::marginalizeOldest(WindowResult& result) {
  const KeyframeInfo leaving = keyframes_.oldest();
  result.marginalized.push_back(estimateOf(leaving));

  // 1. The sensors say what they own there.
  std::vector<std::string> leaving_blocks;
  auto addLeaving = [&](const std::string& name) {
    if (std::find(leaving_blocks.begin(), leaving_blocks.end(), name) == leaving_blocks.end()) {
      leaving_blocks.push_back(name);
    }
  };
  for (const std::string& name :
       {state_names::navPose(leaving.id), state_names::navSpeedBias(leaving.id)}) {
    if (states_.contains(name)) addLeaving(name);
  }
  for (const Sensor& s : sensors_) {
    if (failed_.count(s.name)) continue;
    SensorMarginalizationBatch batch(*this, s.name, leaving.id);
    try {
      callPlugin(sensorPath(s.name), "onMarginalize()", [&] { s.plugin->onMarginalize(batch); });
    } catch (const std::exception& e) {
      for (FactorId id : static_cast<SensorWindowBatch&>(batch.changes()).added()) {
        removeActiveFactor(id, FactorExit::kRetired);
      }
      fail(s.name, s.modality, e.what());
      continue;
    }
    for (const std::string& name : batch.toMarginalize()) {
      const BlockInfo* info = states_.info(name);
      if (info == nullptr || info->status == BlockStatus::kMarginalized) {
        warn("'" + s.name + "' named unknown block '" + name + "' for marginalisation: ignored");
        continue;
      }
      addLeaving(name);
    }
    for (const auto& [name, anchor] : batch.toReanchor()) {
      if (std::find(batch.toMarginalize().begin(), batch.toMarginalize().end(), name) !=
          batch.toMarginalize().end()) {
        warn("'" + s.name + "' both re-anchored and marginalised '" + name +
             "': re-anchoring refused, the block is marginalised");
        continue;
      }
      if (!states_.contains(name) || anchor == leaving.id || !keyframes_.find(anchor)) {
        warn("'" + s.name + "' re-anchored '" + name + "' at keyframe " + std::to_string(anchor) +
             ", which is not a block or not a staying keyframe: ignored");
        continue;
      }
      states_.setAnchor(name, anchor);
    }
  }
  // Any other block still anchored at the leaving keyframe goes with it.
  for (const BlockInfo* info : states_.blocks()) {
    if (info->anchor == leaving.id && info->status != BlockStatus::kMarginalized) {
      addLeaving(info->name);
    }
  }
  keyframes_.popOldest();

  // 2. The active factors touching the leaving blocks.
  const std::set<std::string> leaving_set(leaving_blocks.begin(), leaving_blocks.end());
  std::vector<FactorId> touching;
  std::vector<const Factor*> touching_factors;
  for (const auto& [id, entry] : factors_.active()) {
    for (const std::string& b : entry.factor->blocks()) {
      if (leaving_set.count(b)) {
        touching.push_back(id);
        touching_factors.push_back(entry.factor.get());
        break;
      }
    }
  }

  // 3. The Schur complement into a new prior on the connected blocks.
  std::shared_ptr<MarginalizationPrior> prior;
  if (options_.marginalize && !touching.empty()) {
    auto variable = [&](const std::string& name) {
      const BlockInfo* info = states_.info(name);
      return info != nullptr && in_problem_.count(name) && info->status == BlockStatus::kActive;
    };
    std::vector<std::string> order;
    for (const std::string& b : leaving_blocks) {
      if (variable(b)) order.push_back(b);
    }
    const std::size_t leaving_count = order.size();
    for (const Factor* f : touching_factors) {
      for (const std::string& b : f->blocks()) {
        if (!leaving_set.count(b) && variable(b) &&
            std::find(order.begin() + static_cast<std::ptrdiff_t>(leaving_count), order.end(),
                      b) == order.end()) {
          order.push_back(b);
        }
      }
    }
    if (order.size() > leaving_count) {
      LinearSystem system;
      const int failures = linearize(touching_factors, states_, order, system);
      if (failures > 0) {
        warn("marginalisation of keyframe " + std::to_string(leaving.id) + ": " +
             std::to_string(failures) + " factor(s) could not be evaluated and were dropped");
      }
      int m = 0;
      for (std::size_t i = 0; i < leaving_count; ++i) m += system.tangent_sizes[i];
      Eigen::MatrixXd H_reduced;
      Eigen::VectorXd g_reduced;
      schurComplement(system.H, system.g, m, options_.eigen_threshold, H_reduced, g_reduced);
      Eigen::MatrixXd A;
      Eigen::VectorXd e0;
      squareRootForm(H_reduced, g_reduced, options_.eigen_threshold, A, e0);
      if (A.rows() > 0) {
        std::vector<MarginalizationPrior::Block> blocks;
        for (std::size_t i = leaving_count; i < order.size(); ++i) {
          const BlockInfo* info = states_.info(order[i]);
          const double* x = states_.find(order[i]);
          blocks.push_back({order[i], info->kind, info->ambient_size, info->tangent_size,
                            std::vector<double>(x, x + info->ambient_size)});
        }
        const KeyframeId anchor = keyframes_.empty() ? kNoKeyframe : keyframes_.oldest().id;
        prior = std::make_shared<MarginalizationPrior>(anchor, std::move(blocks), std::move(A),
                                                       std::move(e0));
      }
    }
  }

  // 4. Out with the old factors and blocks, in with the prior.
  for (FactorId id : touching) removeActiveFactor(id, FactorExit::kMarginalized);
  for (const std::string& b : leaving_blocks) removeBlock(b);
  if (prior) addFactor(kKernelOwner, prior);
  factors_.forgetCulledUpTo(leaving.id);
  degraded_.erase(degraded_.begin(), degraded_.lower_bound({leaving.id + 1, std::string()}));
  degenerate_.erase(degenerate_.begin(),
                    degenerate_.lower_bound({leaving.id + 1, std::string()}));
}

bool GraphManager::isDegraded(const std::string& sensor, KeyframeId keyframe) const {
  return degraded_.count({keyframe, sensor}) != 0;
}

void GraphManager::flagDegenerate(const std::string& sensor, KeyframeId keyframe,
                                  double smallest_eigenvalue) {
  const Sensor* owner = nullptr;
  for (const Sensor& s : sensors_) {
    if (s.name == sensor) owner = &s;
  }
  if (owner == nullptr) {
    warn("flagDegenerate(): no sensor named '" + sensor + "': ignored");
    return;
  }
  if (keyframe == kNoKeyframe || !keyframes_.find(keyframe)) {
    warn("'" + sensor + "' flagged keyframe " + std::to_string(keyframe) +
         " degenerate, which is not in the window: ignored");
    return;
  }
  if (!degenerate_.insert({keyframe, sensor}).second) return;
  degenerate_this_window_.push_back(DegradedPair{owner->modality, keyframe, sensor});
  debug("window " + std::to_string(window_index_) + ": frame of '" + sensor + "' on keyframe " +
        std::to_string(keyframe) + " degenerate (smallest eigenvalue " +
        formatParamNumber(smallest_eigenvalue) + ")");
}

WindowResult GraphManager::solveWindow() {
  const auto start = std::chrono::steady_clock::now();
  WindowResult result;
  WindowRecord& record = result.record;
  record.index = window_index_;
  if (keyframes_.empty()) return result;

  for (const Sensor& s : sensors_) {
    if (failed_.count(s.name)) continue;
    SensorWindowBatch batch(*this, s.name);
    try {
      callPlugin(sensorPath(s.name), "emit()", [&] { s.plugin->emit(batch); });
    } catch (const std::exception& e) {
      for (FactorId id : batch.added()) removeActiveFactor(id, FactorExit::kRetired);
      fail(s.name, s.modality, e.what());
    }
  }
  reapplyStatus();
  // Λ_θ of this window's measurements, before the first stage: what it cannot observe is held
  // in both stages (reapplyStatus() gives every block its own manifold and status back first).
  computeObservability(record);
  countFactors(record.factors_before);
  // The first window after a world-frame change converges before the policy judges it.
  judged_loss_->Reset(first_stage_loss_.get(), ceres::DO_NOT_TAKE_OWNERSHIP);
  const bool converged = runSolver(world_transforms_.empty()
                ? options_.lm_iterations_first
                : std::max(options_.lm_iterations_first, options_.lm_iterations_after_world_change));
  judged_loss_->Reset(nullptr, ceres::DO_NOT_TAKE_OWNERSHIP);
  double largest_judged_d2 = 0.0;
  const int culled = cull(record, largest_judged_d2);
  countFactors(record.factors_after);
  // The second stage solves the first stage's problem minus the culled factors and without the
  // robust loss. When nothing was culled, the first stage converged and no kept factor was in
  // the loss's linear part (D <= δ²), that problem is the one already solved: skipped (most
  // windows, those without a new judged factor; the result is the same to the tolerances).
  const double delta = options_.first_stage_huber;
  const bool same_problem =
      culled == 0 && converged && (delta <= 0.0 || largest_judged_d2 <= delta * delta);
  if (!same_problem) runSolver(options_.lm_iterations_second);

  record.oldest = keyframes_.oldest().stamp;
  record.newest_stamp = keyframes_.newest().stamp;
  record.newest = estimateOf(keyframes_.newest());
  record.topology = topologyOfNewest();
  std::sort(degenerate_this_window_.begin(), degenerate_this_window_.end());
  record.degenerate = std::move(degenerate_this_window_);
  degenerate_this_window_.clear();

  while (static_cast<int>(keyframes_.size()) > options_.window) marginalizeOldest(result);

  callEachSensor("report()", [&](SensorPlugin& plugin) {
    for (ReportValue& v : plugin.report()) record.calibration.push_back(std::move(v));
  });
  record.failed = failed_modalities_;
  record.backend_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  ++window_index_;
  created_at_last_solve_ = keyframes_.created();
  failed_.clear();
  failed_modalities_.clear();
  return result;
}

// --- world frame ---

bool GraphManager::declareWorldEnu(const GeodeticPoint& enu_origin) {
  if (world_.enu) {
    const bool same = std::abs(world_.origin.lat_deg - enu_origin.lat_deg) < 1e-9 &&
                      std::abs(world_.origin.lon_deg - enu_origin.lon_deg) < 1e-9 &&
                      std::abs(world_.origin.h_m - enu_origin.h_m) < 1e-6;
    return same;
  }
  world_.enu = true;
  world_.origin = enu_origin;
  return true;
}

bool GraphManager::transformWorld(const Pose& T_new_old, const GeodeticPoint& enu_origin) {
  if (world_.enu) {
    warn("transformWorld: refused, the world is ENU already (it is aligned once; a later "
         "receiver joins it)");
    return false;
  }
  const Eigen::Quaterniond q = T_new_old.q.normalized();
  if (!T_new_old.p.allFinite() || !q.coeffs().allFinite()) return false;
  const Eigen::Matrix3d R = q.toRotationMatrix();
  if ((R.col(2) - Eigen::Vector3d::UnitZ()).norm() > 1e-9) {
    warn("transformWorld: refused a rotation that is not about the vertical axis");
    return false;
  }
  // A plugin's prior on a navigation block is anchored in the old frame; priors that touch no
  // navigation block (calibration, time-offset random walks, feature depths) do not depend on it.
  for (const auto& [id, entry] : factors_.active()) {
    if (entry.owner == kKernelOwner || entry.factor->modality() != modality::kPrior) continue;
    for (const std::string& b : entry.factor->blocks()) {
      if (startsWith(b, "nav/")) {
        debug("transformWorld: refused while '" + entry.owner + "'s prior on '" + b +
              "' is in the window (anchored in the old frame); possible once it is marginalised");
        return false;
      }
    }
  }
  const Pose T(T_new_old.p, q);
  for (const KeyframeInfo& k : keyframes_.all()) {
    if (double* pose = states_.find(state_names::navPose(k.id))) {
      const Pose T_old = Pose::fromArray(pose);
      Pose(R * T_old.p + T.p, (q * T_old.q).normalized()).toArray(pose);
    }
    if (double* sb = states_.find(state_names::navSpeedBias(k.id))) {
      Eigen::Map<Eigen::Vector3d> v(sb);
      v = R * Eigen::Vector3d(v);
    }
  }
  for (FactorId id : priorIds()) {
    const auto old = std::dynamic_pointer_cast<const MarginalizationPrior>(factors_.find(id)->factor);
    std::shared_ptr<MarginalizationPrior> replaced = old->transformed(T);
    removeActiveFactor(id, FactorExit::kRetired);
    addFactor(kKernelOwner, replaced);
  }
  world_transforms_.push_back(T);
  world_.enu = true;
  world_.origin = enu_origin;
  callEachSensor("onWorldTransform()", [&](SensorPlugin& plugin) { plugin.onWorldTransform(T); });
  return true;
}

std::vector<Pose> GraphManager::takeWorldTransforms() {
  std::vector<Pose> out;
  out.swap(world_transforms_);
  return out;
}

}  // namespace vilog::kernel
