#include "lidar_plugin.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <map>
#include <sstream>
#include <cmath>
#include <variant>

#include "front_end.h"
#include "lidar_factor.h"
#include "parallel_chunks.h"
#include "sweep_deskew.h"
#include "vilog/errors.h"
#include "vilog/param_read.h"
#include "vilog/factors/extrinsic_prior.h"
#include "vilog/so3.h"
#include "vilog/state_names.h"

namespace vilog::lidar {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
// Sweeps waiting for their keyframe (the IMU not initialised yet, or its data not there): the
// oldest go beyond this many.
constexpr std::size_t kMaxWaitingSweeps = 4;

std::string at(Timestamp stamp) { return "LiDAR sweep at " + formatSeconds(stamp) + " s: "; }

// At most `count` plane points, as many from each normal class as it has up to an equal share
// (the class: the axis of the LiDAR frame the normal is nearest), each class's evenly spread,
// class after class. A street's plane points are mostly ground and facades; the few that face
// along the street (building ends, gaps) are what holds the along-track translation, and an
// even spread over all plane points would leave them out.
std::vector<PlanePoint> balancedByNormal(const std::vector<PlanePoint>& points, int count) {
  std::array<std::vector<const PlanePoint*>, 3> classes;
  for (const PlanePoint& p : points) {
    int axis = 0;
    p.n_l.cwiseAbs().maxCoeff(&axis);
    classes[axis].push_back(&p);
  }
  // Equal shares, what a short class leaves over going to the others.
  std::array<std::size_t, 3> share{0, 0, 0};
  std::size_t left = static_cast<std::size_t>(count);
  for (int round = 0; round < 3 && left > 0; ++round) {
    std::size_t open = 0;
    for (int c = 0; c < 3; ++c) open += share[c] < classes[c].size();
    if (open == 0) break;
    const std::size_t each = std::max<std::size_t>(1, left / open);
    for (int c = 0; c < 3 && left > 0; ++c) {
      const std::size_t add = std::min({each, classes[c].size() - share[c], left});
      share[c] += add;
      left -= add;
    }
  }
  std::vector<PlanePoint> out;
  for (int c = 0; c < 3; ++c) {
    const std::size_t n = classes[c].size();
    for (std::size_t k = 0; k < share[c]; ++k) out.push_back(*classes[c][k * n / share[c]]);
  }
  return out;
}

}  // namespace

LidarPlugin::LidarPlugin() = default;
LidarPlugin::~LidarPlugin() {
  if (depth_) depth_->detach();
}

void LidarPlugin::configure(const YAML::Node& params, const PluginContext& context) {
  name_ = context.instance.empty() ? "lidar" : context.instance;
  log_ = context.log;
  options_ = readLidarOptions(params, context.config_path);
  book_ = std::make_unique<CorrespondenceBook>(options_.max_points_per_pair);
  front_end_ = FrontEndOptions{};
  front_end_.voxel.leaf_m = options_.voxel_m;
  front_end_.voxel.min_range_m = options_.min_range_m;
  front_end_.planes.neighbours = options_.plane_neighbours;
  front_end_.planes.min_neighbours = std::max(3, options_.plane_neighbours * 2 / 3);
  front_end_.planes.max_neighbour_distance_m = options_.plane_search_m;
  front_end_.planes.max_sigma_m = options_.plane_max_distance_m * 0.6;
  front_end_.planes.min_planarity = options_.plane_min_planarity;
  front_end_.planes.threads = options_.threads;
  association_ = AssociationOptions{};
  association_.fit.neighbours = options_.plane_neighbours;
  association_.fit.max_neighbour_distance_m = options_.plane_search_m;
  association_.fit.max_point_distance_m = options_.plane_max_distance_m;
  association_.fit.min_planarity = options_.plane_min_planarity;
  association_.max_pairs = options_.max_points_per_pair;
  association_.max_residual_m = std::max(0.3, 6.0 * options_.point_sigma_m);
  flat_patch_ = FlatPatchOptions{};
  flat_patch_.neighbours = options_.flat_patch_neighbours;
  // Fewer than the default 10 asked for (3 and up: lidar_options): all of them are needed.
  flat_patch_.min_neighbours = std::min(flat_patch_.min_neighbours, flat_patch_.neighbours);
  flat_patch_.max_neighbour_distance_m = options_.plane_search_m;
  flat_patch_.max_distance_m = options_.plane_max_distance_m;
  pending_.clear();
  frames_.clear();
  last_stamp_.reset();
  sweeps_seen_ = 0;
  priors_emitted_ = false;
  factor_log_.reset();
  if (!options_.factor_log.empty()) {
    factor_log_ = std::make_unique<std::ofstream>(options_.factor_log);
    if (!*factor_log_) {
      throw ConfigError(joinParamKey(context.config_path, "factor_log"),
                        "a file that can be written (" + options_.factor_log + ")");
    }
    *factor_log_ << "factor,keyframe,sweep_stamp_ns,point,keyframe_j,sweep_stamp_j_ns\n";
  }
}

void LidarPlugin::initialize(const SensorContext& context) {
  context_ = context;
  if (log_ == nullptr) log_ = context.log;
  if (depth_) depth_->detach();
  depth_ = std::make_shared<LidarDepthProvider>(options_.depth, [this](KeyframeId kf) {
    LidarDepthProvider::KeyframeMap out;
    const auto it = frames_.find(kf);
    if (it == frames_.end() || !it->second.map) return out;
    out.map_l = &it->second.map->cloud();
    out.T_b_l = currentTbl();
    return out;
  });
  if (options_.offer_depth && context.services != nullptr) {
    if (context.services->find(DepthProvider::kName) != nullptr) {
      if (log_ != nullptr) {
        log_->info("lidar sensor '" + name_ + "': another sensor offers the depth_provider service already; this "
                   "one does not");
      }
    } else {
      context.services->offer(DepthProvider::kName, depth_);
    }
  }
  if (context.states == nullptr) return;
  if (options_.estimate_extrinsic) {
    double x[7];
    options_.T_b_l.toArray(x);
    context.states->create(state_names::extrinsic(name_), ManifoldKind::kPose, 0, x, name_);
  }
  if (options_.estimate_dt) {
    context.states->create(state_names::timeOffset(name_), ManifoldKind::kEuclidean, 1,
                           &options_.dt_init_s, name_);
  }
}

void LidarPlugin::warn(const std::string& message) const {
  if (log_ != nullptr) log_->warn(message);
}

void LidarPlugin::debug(const std::string& message) const {
  if (log_ != nullptr) log_->debug(message);
}

Pose LidarPlugin::currentTbl() const {
  if (options_.estimate_extrinsic && context_.states != nullptr) {
    if (const double* x = context_.states->find(state_names::extrinsic(name_))) {
      return Pose::fromArray(x);
    }
  }
  return options_.T_b_l;
}

double LidarPlugin::currentDt() const {
  if (options_.estimate_dt && context_.states != nullptr) {
    if (const double* x = context_.states->find(state_names::timeOffset(name_))) return x[0];
  }
  return options_.dt_init_s;
}

std::optional<Pose> LidarPlugin::poseOf(KeyframeId kf) const {
  if (context_.states == nullptr) return std::nullopt;
  const double* x = context_.states->find(state_names::navPose(kf));
  if (x == nullptr) return std::nullopt;
  return Pose::fromArray(x);
}

std::shared_ptr<ImuPropagation> LidarPlugin::propagation() const {
  if (!propagation_ && context_.services != nullptr) {
    propagation_ = context_.services->get<ImuPropagation>();
  }
  return propagation_;
}

void LidarPlugin::consume(const MeasurementData& measurement) {
  const auto* sweep = std::get_if<PointCloud>(&measurement);
  if (sweep == nullptr) {
    throw InputError("lidar sensor '" + name_ + "': a measurement that is not a point cloud, at " +
                     formatSeconds(stampOf(measurement)) + " s");
  }
  if (last_stamp_ && sweep->stamp <= *last_stamp_) {
    warn(at(sweep->stamp) + "dropped: its stamp is not after the previous sweep's (" +
         formatSeconds(*last_stamp_) + " s)");
    return;
  }
  PointCloud kept;
  kept.stamp = sweep->stamp;
  kept.points.reserve(sweep->points.size());
  std::vector<std::uint32_t> source;
  source.reserve(sweep->points.size());
  const double min2 = options_.min_range_m * options_.min_range_m;
  const double max2 = options_.max_range_m * options_.max_range_m;
  std::size_t bad = 0;
  for (std::size_t i = 0; i < sweep->points.size(); ++i) {
    const LidarPoint& p = sweep->points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) ||
        !std::isfinite(p.time_offset_s)) {
      ++bad;
      continue;
    }
    const double r2 = double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z;
    if (r2 < min2 || r2 > max2) continue;
    kept.points.push_back(p);
    source.push_back(static_cast<std::uint32_t>(i));
  }
  if (bad > 0) warn(at(sweep->stamp) + std::to_string(bad) + " non-finite point(s) dropped");
  if (kept.points.empty()) {
    warn(at(sweep->stamp) + "dropped: no point within [" + std::to_string(options_.min_range_m) +
         ", " + std::to_string(options_.max_range_m) + "] m");
    return;
  }
  last_stamp_ = sweep->stamp;
  if (sweeps_seen_++ % options_.keyframe_every != 0) return;
  pending_.push_back(Sweep{std::move(kept), std::move(source), kNoKeyframe, 0, 0.0});
  processPending();
}

void LidarPlugin::processPending() {
  if (context_.graph == nullptr) return;
  const std::shared_ptr<ImuPropagation> imu = propagation();
  while (!pending_.empty()) {
    Sweep& sweep = pending_.front();
    if (sweep.keyframe == kNoKeyframe) {
      const double dt0 = currentDt();
      const Timestamp t = sweep.cloud.stamp + fromSeconds(dt0);
      const std::vector<KeyframeInfo> keyframes = context_.graph->keyframes();
      if (!keyframes.empty() && t < keyframes.front().stamp) {
        warn(at(sweep.cloud.stamp) + "dropped: its start is before the window's oldest keyframe");
        pending_.pop_front();
        continue;
      }
      const KeyframeId kf =
          context_.graph->requestNavState(t, fromSeconds(options_.keyframe_tolerance_s));
      if (kf == kNoKeyframe) {
        // No keyframe yet (the IMU is not initialised, or does not reach t): wait, a few.
        while (pending_.size() > kMaxWaitingSweeps) pending_.pop_front();
        return;
      }
      const std::optional<KeyframeInfo> info = context_.graph->keyframe(kf);
      sweep.keyframe = kf;
      sweep.keyframe_stamp = info ? info->stamp : t;
      sweep.dt0_s = dt0;
    }
    if (!imu) return;
    const SweepSpan span = sweepSpan(sweep.cloud, sweep.dt0_s);
    if (imu->coveredUntil() < span.end) return;
    const Pose T_b_l = currentTbl();
    DeskewResult result = deskewSweep(sweep.cloud, *imu, T_b_l, sweep.dt0_s);
    if (result.status == DeskewStatus::kNotReady) return;
    if (result.status == DeskewStatus::kDone) {
      buildFrame(sweep, std::move(result), T_b_l);
    } else {
      warn(at(sweep.cloud.stamp) + "dropped: " + result.message);
    }
    pending_.pop_front();
  }
}

void LidarPlugin::buildFrame(const Sweep& sweep, DeskewResult deskewed, const Pose& T_b_l) {
  if (!context_.graph->keyframe(sweep.keyframe)) return;  // left the window meanwhile
  Frame frame;
  frame.keyframe = sweep.keyframe;
  frame.stamp = sweep.keyframe_stamp;
  frame.dt0_s = sweep.dt0_s;
  NavSample nav;
  if (const std::shared_ptr<ImuPropagation> imu = propagation();
      imu && imu->navStateAt(sweep.keyframe_stamp, nav)) {
    frame.omega_meas = nav.omega_b + nav.bias_gyro;
  }
  const std::vector<Pose> T_bk_b = std::move(deskewed.T_bk_b);
  const std::vector<std::uint32_t> column_of_point = std::move(deskewed.column_of_point);
  FrontEndSweep front = runFrontEnd(std::move(deskewed.cloud), front_end_);
  // At most one plane point per plane voxel: the first (the map is ordered by voxel) whose patch
  // is flat. The voxels' candidates, in order, are tested voxel by voxel in parallel; the points
  // kept are then taken in their order, which is what one pass over them in order keeps.
  const std::vector<PlanePoint>& candidates = front.plane_points;
  const double cell = options_.plane_voxel_m;
  std::map<std::array<long, 3>, std::size_t> cell_of_key;
  std::vector<std::vector<std::size_t>> cells;  // candidate indices, ascending
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const Eigen::Vector3d& p = candidates[k].p_l;
    const std::array<long, 3> key{static_cast<long>(std::floor(p.x() / cell)), static_cast<long>(std::floor(p.y() / cell)),
                                  static_cast<long>(std::floor(p.z() / cell))};
    const auto [it, inserted] = cell_of_key.emplace(key, cells.size());
    if (inserted) cells.emplace_back();
    cells[it->second].push_back(k);
  }
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::vector<std::size_t> kept(cells.size(), kNone);
  const PlaneMap& map = *front.map;
  forEachChunk(cells.size(), 64, options_.threads, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c < end; ++c) {
      for (std::size_t k : cells[c]) {
        if (flat_patch_.neighbours == 0 || isFlatPatch(map.cloud(), map.index(), candidates[k], flat_patch_)) {
          kept[c] = k;
          break;
        }
      }
    }
  });
  kept.erase(std::remove(kept.begin(), kept.end(), kNone), kept.end());
  std::sort(kept.begin(), kept.end());
  std::vector<PlanePoint> thinned;
  thinned.reserve(kept.size());
  for (std::size_t k : kept) thinned.push_back(candidates[k]);
  frame.plane_points = balancedByNormal(thinned, 2 * options_.max_points_per_pair);
  frame.sweep_stamp = sweep.cloud.stamp;
  frame.plane_origins.reserve(frame.plane_points.size());
  frame.T_b_l_deskew = T_b_l;
  for (const PlanePoint& p : frame.plane_points) {
    const std::uint32_t kept = front.map_source.at(p.index);  // index in sweep.cloud
    const LidarPoint& raw = sweep.cloud.points.at(kept);
    frame.plane_origins.push_back(PlanePointOrigin{sweep.source.at(kept), Eigen::Vector3d(raw.x, raw.y, raw.z),
                                                   T_bk_b.at(column_of_point.at(kept))});
  }
  frame.map = std::move(front.map);
  debug(at(sweep.cloud.stamp) + "keyframe " + std::to_string(sweep.keyframe) + ", " +
        std::to_string(frame.map->cloud().points.size()) + " map points, " +
        std::to_string(frame.plane_points.size()) + " plane points");
  frames_[sweep.keyframe] = std::move(frame);
}

Timestamp LidarPlugin::readyUntil() const {
  const std::shared_ptr<ImuPropagation> imu = propagation();
  for (const Sweep& sweep : pending_) {
    if (sweep.keyframe == kNoKeyframe) {
      return sweep.cloud.stamp + fromSeconds(currentDt()) - 1;
    }
    const SweepSpan span = sweepSpan(sweep.cloud, sweep.dt0_s);
    if (!imu || imu->coveredUntil() < span.end) return sweep.keyframe_stamp - 1;
    // Covered: emit() de-skews it before it associates.
  }
  return kTimestampMax;
}

void LidarPlugin::emit(WindowBatch& batch) {
  processPending();
  if (!priors_emitted_ && context_.states != nullptr) {
    if (options_.estimate_extrinsic) {
      batch.add(std::make_shared<ExtrinsicPrior>(state_names::extrinsic(name_), options_.T_b_l,
                                                 options_.extrinsic_sigma_m,
                                                 options_.extrinsic_sigma_deg * kDegToRad));
    }
    if (options_.estimate_dt) {
      batch.add(std::make_shared<ScalarPrior>(state_names::timeOffset(name_), options_.dt_init_s,
                                              options_.dt_sigma_s));
    }
    priors_emitted_ = true;
  }
  book_->sync([this](FactorId id) { return context_.graph->isActive(id); });
  redeskewFrames();
  // Every frame i of the window against the pairs_back frames before it. The graph is read here,
  // in this thread; the pairs are associated in parallel (each reads only its two frames), and
  // their factors added in this order, which is the serial one.
  const Pose T_b_l = currentTbl();
  std::vector<FramePairs> frames;
  std::vector<PairAssociation> pairs;
  for (auto it = frames_.begin(); it != frames_.end(); ++it) {
    const Frame& frame_i = it->second;
    const std::optional<Pose> T_w_bi = poseOf(frame_i.keyframe);
    if (!T_w_bi || context_.graph->isDegraded(name_, frame_i.keyframe)) continue;
    FramePairs entry{&frame_i, *T_w_bi, pairs.size(), pairs.size()};
    auto j_it = it;
    for (int back = 0; back < options_.pairs_back && j_it != frames_.begin(); ++back) {
      --j_it;
      const std::optional<Pose> T_w_bj = poseOf(j_it->second.keyframe);
      if (!T_w_bj) continue;
      const Pose T_lj_li = T_b_l.inverse() * T_w_bj->inverse() * (*T_w_bi) * T_b_l;
      pairs.push_back(PairAssociation{&frame_i, &j_it->second, *T_w_bj, T_lj_li, {}});
    }
    entry.end = pairs.size();
    frames.push_back(entry);
  }
  forEachChunk(pairs.size(), 1, options_.threads, [&](std::size_t k, std::size_t, std::size_t) {
    PairAssociation& pair = pairs[k];
    pair.found = associatePlanes(pair.frame_i->plane_points, pair.T_lj_li, *pair.frame_j->map, association_);
  });
  for (const FramePairs& f : frames) addFactors(f, pairs, T_b_l, batch);
}

void LidarPlugin::redeskewFrames() {
  // A frame was de-skewed with the T_b_l of its sweep's arrival; with a 2° error the distortion
  // left is ~5 mm per metre of range (issue 11). Its plane points are de-skewed again once T_b_l
  // has moved by more than this since (0.01° leaves ≤ 2 mm at 80 m); its map, which frame j's
  // plane fits use, is not.
  constexpr double kMoveM = 1e-3;
  constexpr double kMoveRad = 0.01 * kDegToRad;
  const Pose T_b_l = currentTbl();
  for (auto& [kf, frame] : frames_) {
    const Pose delta = frame.T_b_l_deskew.inverse() * T_b_l;
    if (delta.p.norm() <= kMoveM && so3::log(delta.q).norm() <= kMoveRad) continue;
    for (std::size_t k = 0; k < frame.plane_points.size(); ++k) {
      const PlanePointOrigin& origin = frame.plane_origins[k];
      frame.plane_points[k].p_l = redeskewPoint(origin.p_raw, origin.T_bk_b, T_b_l);
    }
    frame.T_b_l_deskew = T_b_l;
  }
}

void LidarPlugin::addFactors(const FramePairs& pairs_of_i, const std::vector<PairAssociation>& pairs,
                             const Pose& T_b_l, WindowBatch& batch) {
  const Frame& frame_i = *pairs_of_i.frame;
  const Pose& T_w_bi = pairs_of_i.T_w_bi;
  LidarPlaneFactor::Calibration calibration;
  calibration.T_b_l = T_b_l;
  calibration.dt_s = currentDt();
  if (options_.estimate_extrinsic) calibration.extrinsic_block = state_names::extrinsic(name_);
  if (options_.estimate_dt) calibration.dt_block = state_names::timeOffset(name_);

  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
  int added = 0;
  for (std::size_t k = pairs_of_i.begin; k < pairs_of_i.end; ++k) {
    const Frame& frame_j = *pairs[k].frame_j;
    const Pose& T_w_bj = pairs[k].T_w_bj;
    for (const PlaneCorrespondence& c : pairs[k].found) {
      const CorrespondenceKey key{frame_i.keyframe, c.point, frame_j.keyframe};
      const CorrespondenceBook::Offer offer = book_->offer(key);
      if (!offer.allowed()) continue;
      LidarPlaneFactor::Correspondence corr;
      corr.i = frame_i.keyframe;
      corr.j = frame_j.keyframe;
      corr.p_li = c.p_i;
      corr.n_lj = c.n_j;
      corr.d_lj = c.d_j;
      corr.weight = 1.0 / options_.point_sigma_m;
      corr.omega_meas_i = frame_i.omega_meas;
      corr.omega_meas_j = frame_j.omega_meas;
      corr.dt0_i = frame_i.dt0_s;
      corr.dt0_j = frame_j.dt0_s;
      const FactorId id = batch.add(std::make_shared<LidarPlaneFactor>(corr, calibration));
      if (offer.retire) batch.retire(*offer.retire);
      book_->commit(key, id);
      if (factor_log_) {
        *factor_log_ << id << ',' << frame_i.keyframe << ',' << frame_i.sweep_stamp << ','
                     << frame_i.plane_origins.at(c.point).source << ',' << frame_j.keyframe << ','
                     << frame_j.sweep_stamp << '\n';
      }
      ++added;
      // The frame's information on its own pose: ∂e/∂[δp, δθ/L] of pose i.
      const Eigen::Vector3d n_w = T_w_bj.q * (T_b_l.q * c.n_j);
      const Eigen::Vector3d a_w = T_w_bi.q * (T_b_l * c.p_i);
      Eigen::Matrix<double, 6, 1> g;
      g.head<3>() = n_w;
      g.tail<3>() = -(so3::hat(a_w).transpose() * n_w) / options_.degenerate_length_m;
      g *= corr.weight;
      information += g * g.transpose();
    }
  }
  if (added > 0 && options_.degenerate_min_eigenvalue > 0.0) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(information);
    const double smallest = es.eigenvalues()(0);
    std::string text = "keyframe " + std::to_string(frame_i.keyframe) + ": " + std::to_string(added) +
                       " correspondence(s), smallest information eigenvalue " + std::to_string(smallest);
    if (smallest < options_.degenerate_min_eigenvalue) {
      // The weakest direction only when it is flagged: this runs for every keyframe of every window.
      std::ostringstream along;
      along << es.eigenvectors().col(0).transpose().format(Eigen::IOFormat(3, 0, ", "));
      text += " along [" + along.str() + "] (w: δp, δθ·L)";
    }
    debug(text);
    if (smallest < options_.degenerate_min_eigenvalue) {
      context_.graph->flagDegenerate(name_, frame_i.keyframe, smallest);
    }
  }
}

void LidarPlugin::onMarginalize(MarginalizationBatch& batch) {
  const KeyframeId leaving = batch.leaving();
  frames_.erase(frames_.begin(), frames_.upper_bound(leaving));
  book_->forgetUpTo(leaving);
  for (auto it = pending_.begin(); it != pending_.end();) {
    it = (it->keyframe != kNoKeyframe && it->keyframe <= leaving) ? pending_.erase(it) : it + 1;
  }
}

std::vector<ReportValue> LidarPlugin::report() const {
  const Pose T = currentTbl();
  std::vector<ReportValue> out;
  out.push_back({name_ + ".extrinsic", {T.p.x(), T.p.y(), T.p.z(), T.q.x(), T.q.y(), T.q.z(), T.q.w()}});
  out.push_back({name_ + ".dt_s", {currentDt()}});
  out.push_back({name_ + ".frames", {static_cast<double>(frames_.size())}});
  return out;
}

}  // namespace vilog::lidar
