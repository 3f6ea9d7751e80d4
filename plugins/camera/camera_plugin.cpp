#include "camera_plugin.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <unordered_set>
#include <variant>

#include "anchor_noise.h"
#include "depth_prior_factor.h"
#include "offset_random_walk.h"
#include "triangulation.h"
#include "vilog/errors.h"
#include "vilog/factors/extrinsic_prior.h"
#include "vilog/param_read.h"
#include "vilog/state_names.h"

namespace vilog::camera {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
// Frames waiting for their keyframe (the IMU not initialised yet): the oldest go beyond this.
constexpr std::size_t kMaxWaitingFrames = 4;
// A ray disagreeing with the triangulated point by more than χ²(2, 0.999) is left out of the
// triangulation (triangulateConsistent): a gross error (a wrong track), not the policy's test.
constexpr double kTriangulationGate = 13.8155;

std::string at(Timestamp stamp) { return "camera frame at " + formatSeconds(stamp) + " s: "; }

}  // namespace

CameraPlugin::CameraPlugin() = default;
CameraPlugin::~CameraPlugin() = default;

void CameraPlugin::configure(const YAML::Node& params, const PluginContext& context) {
  name_ = context.instance.empty() ? "camera" : context.instance;
  log_ = context.log;
  options_ = readCameraOptions(params, context.config_path);
  pending_.clear();
  keyframes_.clear();
  tracks_.clear();
  retired_.clear();
  waiting_factors_.clear();
  newest_keyframe_ = kNoKeyframe;
  last_stamp_.reset();
  tracker_.reset();
  last_image_stamp_.reset();
  frames_with_features_ = 0;
  factors_made_ = 0;
  features_made_ = 0;
  depth_priors_made_ = 0;
  depth_provider_.reset();
  depth_provider_looked_up_ = false;
  feature_log_.reset();
  if (!options_.feature_log.empty()) {
    feature_log_ = std::make_unique<std::ofstream>(options_.feature_log);
    if (!*feature_log_) {
      throw ConfigError(joinParamKey(context.config_path, "feature_log"),
                        "a file that can be written (" + options_.feature_log + ")");
    }
    *feature_log_ << "id,anchor_stamp_ns,x,y,lambda,lambda_made,prior_z_m,prior_sigma_m,prior_gap_s\n";
    feature_log_->precision(12);
  }
  priors_emitted_ = false;
  last_dt_s_ = options_.dt_init_s;
}

void CameraPlugin::initialize(const SensorContext& context) {
  context_ = context;
  if (log_ == nullptr) log_ = context.log;
  if (context.states == nullptr) return;
  if (options_.estimate_extrinsic) {
    double x[7];
    options_.T_b_c.toArray(x);
    context.states->create(state_names::extrinsic(name_), ManifoldKind::kPose, 0, x, name_);
  }
  if (options_.estimate_dt && options_.dt_mode == OffsetEstimation::kShared) {
    context.states->create(state_names::timeOffset(name_), ManifoldKind::kEuclidean, 1,
                           &options_.dt_init_s, name_);
  }
}

void CameraPlugin::warn(const std::string& message) const {
  if (log_ != nullptr) log_->warn(message);
}

std::string CameraPlugin::featureBlock(std::uint64_t id) const {
  return state_names::feature(name_, id);
}

Pose CameraPlugin::currentTbc() const {
  if (options_.estimate_extrinsic && context_.states != nullptr) {
    if (const double* x = context_.states->find(state_names::extrinsic(name_))) {
      return Pose::fromArray(x);
    }
  }
  return options_.T_b_c;
}

double CameraPlugin::dtOf(KeyframeId kf) const {
  if (!options_.estimate_dt || context_.states == nullptr) return options_.dt_init_s;
  const std::string block = options_.dt_mode == OffsetEstimation::kShared
                                ? state_names::timeOffset(name_)
                                : state_names::timeOffsetAt(name_, kf);
  if (const double* x = context_.states->find(block)) return x[0];
  return options_.dt_init_s;
}

double CameraPlugin::currentDt() const {
  if (!options_.estimate_dt) return options_.dt_init_s;
  if (options_.dt_mode == OffsetEstimation::kShared) return dtOf(kNoKeyframe);
  // Per keyframe: the newest camera keyframe's offset still in the window.
  for (auto it = keyframes_.rbegin(); it != keyframes_.rend(); ++it) {
    if (context_.states != nullptr &&
        context_.states->find(state_names::timeOffsetAt(name_, it->first)) != nullptr) {
      return dtOf(it->first);
    }
  }
  return last_dt_s_;
}

std::optional<Pose> CameraPlugin::poseOf(KeyframeId kf) const {
  if (context_.states == nullptr) return std::nullopt;
  const double* x = context_.states->find(state_names::navPose(kf));
  if (x == nullptr) return std::nullopt;
  return Pose::fromArray(x);
}

std::size_t CameraPlugin::featureCount() const {
  std::size_t n = 0;
  for (const auto& [id, track] : tracks_) n += track.has_block;
  return n;
}

void CameraPlugin::consume(const MeasurementData& measurement) {
  if (const auto* image = std::get_if<Image>(&measurement)) {
    if (last_image_stamp_ && image->stamp <= *last_image_stamp_) {
      warn("camera image at " + formatSeconds(image->stamp) + " s dropped: its stamp is not after the previous image's (" +
           formatSeconds(*last_image_stamp_) + " s)");
      return;
    }
    if (!tracker_) tracker_ = std::make_unique<FeatureTracker>(options_.intrinsics, options_.tracker);
    FeatureFrame tracked;
    try {
      tracked = tracker_->track(*image);
    } catch (const InputError& e) {
      throw InputError("camera sensor '" + name_ + "': " + e.what());
    }
    last_image_stamp_ = image->stamp;
    consumeFrame(tracked);
    return;
  }
  const auto* frame = std::get_if<FeatureFrame>(&measurement);
  if (frame == nullptr) {
    throw InputError("camera sensor '" + name_ + "': a measurement that is neither an image nor a feature frame, at " +
                     formatSeconds(stampOf(measurement)) + " s");
  }
  consumeFrame(*frame);
}

void CameraPlugin::consumeFrame(const FeatureFrame& input) {
  const FeatureFrame* frame = &input;
  if (last_stamp_ && frame->stamp <= *last_stamp_) {
    warn(at(frame->stamp) + "dropped: its stamp is not after the previous frame's (" +
         formatSeconds(*last_stamp_) + " s)");
    return;
  }
  if (frame->features.empty()) {  // darkness: nothing seen, nothing asked
    processPending();  // but a frame waiting for its keyframe may get it now
    return;
  }
  PendingFrame kept;
  kept.stamp = frame->stamp;
  kept.features.reserve(frame->features.size());
  std::unordered_set<std::uint64_t> ids;
  std::size_t bad = 0, outside = 0, repeated = 0;
  const CameraModel& K = options_.intrinsics;
  for (const Feature& f : frame->features) {
    if (!f.uv.allFinite() || !f.velocity_px.allFinite()) {
      ++bad;
      continue;
    }
    if (!K.inImage(f.uv)) {
      ++outside;
      continue;
    }
    if (!ids.insert(f.id).second) {
      ++repeated;
      continue;
    }
    const std::optional<Eigen::Vector2d> xy = K.undistort(f.uv);
    if (!xy) {
      ++outside;
      continue;
    }
    Eigen::Matrix2d J;
    K.distort(*xy, &J);
    FrameFeature ff;
    ff.id = f.id;
    ff.xy = *xy;
    ff.velocity = J.inverse() * f.velocity_px;
    ff.sqrt_information = J / options_.pixel_sigma_px;
    if (!ff.velocity.allFinite() || !ff.sqrt_information.allFinite()) {
      ++bad;
      continue;
    }
    kept.features.push_back(ff);
  }
  if (bad + outside + repeated > 0) {
    warn(at(frame->stamp) + std::to_string(bad) + " non-finite, " + std::to_string(outside) +
         " outside the image or the model, " + std::to_string(repeated) +
         " repeated feature(s) dropped");
  }
  if (kept.features.empty()) return;
  last_stamp_ = frame->stamp;
  if (frames_with_features_++ % options_.keyframe_every != 0) return;
  kept.dt0_s = currentDt();
  pending_.push_back(std::move(kept));
  processPending();
}

void CameraPlugin::onKeyframe(const KeyframeInfo& /*keyframe*/) { processPending(); }

void CameraPlugin::processPending() {
  // Not again from the onKeyframe() of a keyframe this very call asked for.
  if (context_.graph == nullptr || processing_pending_) return;
  processing_pending_ = true;
  struct Done {
    bool& flag;
    ~Done() { flag = false; }
  } done{processing_pending_};
  while (!pending_.empty()) {
    const PendingFrame& frame = pending_.front();
    const double dt0 = frame.dt0_s;
    const Timestamp t = frame.stamp + fromSeconds(dt0);
    const std::vector<KeyframeInfo> keyframes = context_.graph->keyframes();
    if (!keyframes.empty() && t < keyframes.front().stamp) {
      warn(at(frame.stamp) + "dropped: its time is before the window's oldest keyframe");
      pending_.pop_front();
      continue;
    }
    const KeyframeId kf =
        context_.graph->requestNavState(t, fromSeconds(options_.keyframe_tolerance_s));
    if (kf == kNoKeyframe) {
      // No keyframe yet (the IMU is not initialised, or does not reach t): wait, a few.
      while (pending_.size() > kMaxWaitingFrames) pending_.pop_front();
      return;
    }
    const std::optional<KeyframeInfo> info = context_.graph->keyframe(kf);
    registerFrame(kf, info ? info->stamp : t, frame, dt0);
    pending_.pop_front();
  }
}

void CameraPlugin::registerFrame(KeyframeId kf, Timestamp kf_stamp, const PendingFrame& frame,
                                 double dt_requested) {
  // δt₀ of eq. 8 is where the keyframe is: t_kf = t_stamp + δt₀. It is the offset asked with,
  // unless an existing keyframe within keyframe_tolerance_s was reused (then it differs by up
  // to the tolerance, and the compensation covers that too).
  const double dt0 = toSeconds(kf_stamp - frame.stamp);
  if (keyframes_.count(kf) != 0) {
    warn(at(frame.stamp) + "dropped: keyframe " + std::to_string(kf) +
         " already has a frame of this camera");
    return;
  }
  if (options_.estimate_dt && options_.dt_mode == OffsetEstimation::kPerKeyframe &&
      context_.states != nullptr) {
    const std::string block = state_names::timeOffsetAt(name_, kf);
    context_.states->create(block, ManifoldKind::kEuclidean, 1, &dt_requested, name_, kf);
    // The random walk from the previous camera keyframe's offset; the first one (or one after
    // a gap longer than the window) gets the initial prior instead.
    std::optional<std::pair<KeyframeId, CameraKeyframe>> previous;
    for (const auto& [id, k] : keyframes_) {
      if (k.stamp < kf_stamp && (!previous || k.stamp > previous->second.stamp)) {
        previous = std::make_pair(id, k);
      }
    }
    const std::string previous_block =
        previous ? state_names::timeOffsetAt(name_, previous->first) : std::string();
    if (previous && context_.states->find(previous_block) != nullptr) {
      waiting_factors_.push_back(std::make_shared<OffsetRandomWalk>(
          previous_block, block, options_.dt_random_walk_sigma,
          toSeconds(kf_stamp - previous->second.stamp)));
    } else {
      waiting_factors_.push_back(std::make_shared<ScalarPrior>(
          block, previous ? dt_requested : options_.dt_init_s, options_.dt_sigma_s));
    }
  }
  keyframes_[kf] = CameraKeyframe{kf_stamp, dt0};
  if (newest_keyframe_ == kNoKeyframe || kf_stamp >= keyframes_[newest_keyframe_].stamp) {
    newest_keyframe_ = kf;
  }
  for (const FrameFeature& f : frame.features) {
    if (retired_.count(f.id) != 0) continue;
    Track& track = tracks_[f.id];
    TrackObservation obs;
    obs.observation.keyframe = kf;
    obs.observation.xy = f.xy;
    obs.observation.velocity = f.velocity;
    obs.observation.dt0_s = dt0;
    obs.sqrt_information = f.sqrt_information;
    obs.stamp = kf_stamp;
    track.observations[kf] = obs;
    track.last_keyframe = kf;
  }
}

Timestamp CameraPlugin::readyUntil() const {
  if (!pending_.empty()) return pending_.front().stamp + fromSeconds(pending_.front().dt0_s) - 1;
  return kTimestampMax;
}

ReprojectionFactor::Calibration CameraPlugin::calibrationFor(KeyframeId i, KeyframeId j) const {
  ReprojectionFactor::Calibration c;
  c.T_b_c = options_.T_b_c;
  if (options_.estimate_extrinsic) c.extrinsic_block = state_names::extrinsic(name_);
  c.dt_s = options_.dt_init_s;
  if (options_.estimate_dt) {
    if (options_.dt_mode == OffsetEstimation::kShared) {
      c.offset_mode = ReprojectionFactor::OffsetMode::kShared;
      c.dt_block_i = c.dt_block_j = state_names::timeOffset(name_);
    } else {
      c.offset_mode = ReprojectionFactor::OffsetMode::kPerKeyframe;
      c.dt_block_i = state_names::timeOffsetAt(name_, i);
      c.dt_block_j = state_names::timeOffsetAt(name_, j);
    }
  }
  return c;
}

void CameraPlugin::emit(WindowBatch& batch) {
  processPending();
  if (!priors_emitted_ && context_.states != nullptr) {
    if (options_.estimate_extrinsic) {
      batch.add(std::make_shared<ExtrinsicPrior>(state_names::extrinsic(name_), options_.T_b_c,
                                                 options_.extrinsic_sigma_m,
                                                 options_.extrinsic_sigma_deg * kDegToRad));
    }
    if (options_.estimate_dt && options_.dt_mode == OffsetEstimation::kShared) {
      batch.add(std::make_shared<ScalarPrior>(state_names::timeOffset(name_), options_.dt_init_s,
                                              options_.dt_sigma_s));
    }
    priors_emitted_ = true;
  }
  for (const std::shared_ptr<const Factor>& f : waiting_factors_) {
    // Every block still there (a keyframe may have left before this emit).
    const bool present = std::all_of(f->blocks().begin(), f->blocks().end(), [&](const std::string& b) {
      return context_.states->find(b) != nullptr;
    });
    if (present) batch.add(f);
  }
  waiting_factors_.clear();
  for (auto& [id, track] : tracks_) {
    if (!track.has_block) {
      tryTriangulate(id, track, batch);
      continue;
    }
    for (auto& [kf, obs] : track.observations) {
      if (!obs.offered) addFactor(id, track, kf, batch);
    }
  }
}

void CameraPlugin::tryTriangulate(std::uint64_t id, Track& track, WindowBatch& batch) {
  if (track.observations.size() < 2 || context_.states == nullptr) return;
  const Pose T_b_c = currentTbc();
  std::vector<Ray> rays;
  std::vector<Eigen::Matrix2d> sqrt_information;
  std::vector<KeyframeId> order;
  // Observations on degraded frames are never used (their factors are refused, and their rays
  // are as wrong as the frame).
  for (const auto& [kf, obs] : track.observations) {
    if (!context_.graph->isDegraded(name_, kf)) order.push_back(kf);
  }
  if (order.size() < 2) return;
  std::sort(order.begin(), order.end(), [&](KeyframeId a, KeyframeId b) {
    return track.observations.at(a).stamp < track.observations.at(b).stamp;
  });
  if (options_.depth_prior && depthProvider() != nullptr && tryDepthPrior(id, track, order, batch)) return;
  for (KeyframeId kf : order) {
    const std::optional<Pose> T_w_b = poseOf(kf);
    if (!T_w_b) return;
    rays.push_back(Ray{*T_w_b * T_b_c, track.observations.at(kf).observation.xy});
    sqrt_information.push_back(track.observations.at(kf).sqrt_information);
  }
  // The point from the rays that agree (a wrong observation would put it anywhere and make the
  // track's right ones look inconsistent); the anchor is the first of those. A wrong ray after
  // the anchor still gets its factor (the policy judges it); one before it is dropped.
  const std::optional<ConsistentTriangulation> consistent =
      triangulateConsistent(rays, sqrt_information, options_.min_depth_m, kTriangulationGate);
  if (!consistent || consistent->point.parallax_rad < options_.min_parallax_deg * kDegToRad) return;
  const std::size_t first = static_cast<std::size_t>(
      std::find(consistent->inlier.begin(), consistent->inlier.end(), true) - consistent->inlier.begin());
  const KeyframeId anchor = order[first];
  for (std::size_t k = 0; k < first; ++k) track.observations.erase(order[k]);
  const Eigen::Vector3d p_c = rays[first].T_w_c.inverse() * consistent->point.p_w;
  if (!(p_c.z() < options_.max_depth_m)) return;
  if (!createFeature(id, track, anchor, 1.0 / p_c.z())) return;
  for (std::size_t k = first + 1; k < order.size(); ++k) addFactor(id, track, order[k], batch);
}

bool CameraPlugin::createFeature(std::uint64_t id, Track& track, KeyframeId anchor, double lambda) {
  const std::string block = featureBlock(id);
  if (context_.states->find(block) != nullptr) return false;  // cannot happen: ids are retired once
  context_.states->create(block, ManifoldKind::kEuclidean, 1, &lambda, name_, anchor);
  track.has_block = true;
  track.anchor = anchor;
  track.observations.at(anchor).offered = true;
  track.lambda_made = lambda;
  ++features_made_;
  return true;
}

Eigen::Vector2d CameraPlugin::compensatedXy(KeyframeId kf, const TrackObservation& obs) const {
  return obs.observation.xy - (dtOf(kf) - obs.observation.dt0_s) * obs.observation.velocity;
}

const DepthProvider* CameraPlugin::depthProvider() {
  // Looked up when first needed (the first feature, after every sensor initialised), once.
  if (!depth_provider_looked_up_ && context_.services != nullptr) {
    depth_provider_ = context_.services->get<DepthProvider>();
    depth_provider_looked_up_ = true;
  }
  return depth_provider_.get();
}

bool CameraPlugin::tryDepthPrior(std::uint64_t id, Track& track, const std::vector<KeyframeId>& order,
                                 WindowBatch& batch) {
  const KeyframeId anchor = order.front();
  const TrackObservation& a = track.observations.at(anchor);
  const std::optional<Pose> T_w_a = poseOf(anchor);
  if (!T_w_a) return false;
  const Pose T_b_c = currentTbc();
  // The anchor's ray as the factor sees it (eq. 8's compensation at the current offset).
  const Eigen::Vector2d xy = compensatedXy(anchor, a);
  const double ray_per_z = std::sqrt(1.0 + xy.squaredNorm());
  // The maps asked: the anchor's, then the window's keyframes nearest to its time (a LiDAR's).
  std::vector<std::pair<Timestamp, KeyframeId>> candidates;
  const Timestamp max_gap = fromSeconds(options_.depth_prior_max_gap_s);
  for (const KeyframeInfo& k : context_.graph->keyframes()) {
    const Timestamp gap = k.stamp > a.stamp ? k.stamp - a.stamp : a.stamp - k.stamp;
    if (k.id == anchor || gap <= max_gap) candidates.emplace_back(k.id == anchor ? -1 : gap, k.id);
  }
  std::sort(candidates.begin(), candidates.end());
  std::optional<CameraDepth> depth;
  double depth_gap_s = 0.0;
  for (const auto& [gap, k] : candidates) {
    const std::optional<Pose> T_w_k = k == anchor ? T_w_a : poseOf(k);
    if (!T_w_k) continue;
    const BodyRay ray = cameraRayInBody(T_w_k->inverse() * *T_w_a * T_b_c, xy);
    const std::optional<DepthEstimate> e =
        depth_provider_->depthAlongRay(k, ray.origin_k, ray.direction_k, options_.max_depth_m * ray_per_z);
    if (!e) continue;
    // The ray's own direction error δθ moves the point met on the plane by t·δθ·tan(incidence)
    // along the ray (the service's σ knows only the map's errors).
    double sigma_m = e->sigma_m;
    if (options_.depth_prior_bearing_sigma_deg > 0.0) {
      const double cos_incidence = std::max(std::abs(e->normal_k.dot(ray.direction_k)), 0.2);
      const double tan_incidence = std::sqrt(1.0 - cos_incidence * cos_incidence) / cos_incidence;
      const double along = e->depth_m * options_.depth_prior_bearing_sigma_deg * kDegToRad * tan_incidence;
      sigma_m = std::sqrt(sigma_m * sigma_m + along * along);
    }
    depth = cameraDepthAlongRay(e->depth_m, sigma_m, xy);
    if (const std::optional<KeyframeInfo> info = context_.graph->keyframe(k)) depth_gap_s = toSeconds(info->stamp - a.stamp);
    break;
  }
  if (!depth || !(depth->z_m > options_.min_depth_m) || !(depth->z_m < options_.max_depth_m) ||
      !(depth->sigma_m > 0.0) || !(depth->sigma_m <= DepthPriorFactor::kMaxRelativeSigma * depth->z_m)) {
    return false;
  }
  // A later observation must agree with the point (the triangulation's gate): a wrong anchor
  // observation (a tracker's jump) or a ray past the LiDAR's surface would be kept otherwise.
  const Eigen::Vector3d p_w = (*T_w_a * T_b_c) * (Eigen::Vector3d(xy.x(), xy.y(), 1.0) * depth->z_m);
  bool agreed = false;
  for (std::size_t k = 1; k < order.size() && !agreed; ++k) {
    const TrackObservation& o = track.observations.at(order[k]);
    const std::optional<Pose> T_w_b = poseOf(order[k]);
    if (!T_w_b) continue;
    const Eigen::Vector3d p_c = (*T_w_b * T_b_c).inverse() * p_w;
    if (!(p_c.z() > options_.min_depth_m)) continue;
    const Eigen::Vector2d xy_k = compensatedXy(order[k], o);
    const Eigen::Vector2d r = o.sqrt_information * (p_c.head<2>() / p_c.z() - xy_k);
    agreed = r.squaredNorm() <= kTriangulationGate;
  }
  if (!agreed) return false;
  if (!createFeature(id, track, anchor, 1.0 / depth->z_m)) return false;
  track.prior_z_m = depth->z_m;
  track.prior_sigma_m = depth->sigma_m;
  track.prior_gap_s = depth_gap_s;
  track.depth_prior = batch.add(std::make_shared<DepthPriorFactor>(featureBlock(id), anchor, depth->z_m, depth->sigma_m));
  ++depth_priors_made_;
  for (std::size_t k = 1; k < order.size(); ++k) addFactor(id, track, order[k], batch);
  return true;
}

void CameraPlugin::addFactor(std::uint64_t id, Track& track, KeyframeId j, WindowBatch& batch) {
  TrackObservation& obs = track.observations.at(j);
  obs.offered = true;
  if (j == track.anchor || context_.graph->isDegraded(name_, j)) return;
  const TrackObservation& anchor = track.observations.at(track.anchor);
  const Eigen::Matrix2d sqrt_information =
      options_.anchor_noise ? whiteningWithAnchorNoise(anchor.sqrt_information, obs.sqrt_information)
                            : obs.sqrt_information;
  obs.factor = batch.add(std::make_shared<ReprojectionFactor>(
      featureBlock(id), anchor.observation, obs.observation, sqrt_information,
      calibrationFor(track.anchor, j)));
  if (!obs.made) ++factors_made_;
  obs.made = true;
}

bool CameraPlugin::reanchor(std::uint64_t id, Track& track, MarginalizationBatch& batch) {
  const KeyframeId leaving = batch.leaving();
  if (track.last_keyframe != newest_keyframe_) return false;  // the track has ended
  std::vector<KeyframeId> active;
  for (const auto& [kf, obs] : track.observations) {
    if (kf != leaving && obs.factor && context_.graph->isActive(*obs.factor)) active.push_back(kf);
  }
  if (active.size() < 2) return false;
  std::sort(active.begin(), active.end(), [&](KeyframeId a, KeyframeId b) {
    return track.observations.at(a).stamp < track.observations.at(b).stamp;
  });
  const KeyframeId new_anchor = active.front();
  const std::optional<Pose> T_w_bi = poseOf(leaving);
  const std::optional<Pose> T_w_ba = poseOf(new_anchor);
  double* lambda = context_.states->find(featureBlock(id));
  if (!T_w_bi || !T_w_ba || lambda == nullptr || !(*lambda > 0.0)) return false;
  // The point from the old anchor (its ray compensated as the factor does), into the new one.
  const Pose T_b_c = currentTbc();
  const TrackObservation& old_anchor = track.observations.at(leaving);
  const Eigen::Vector2d xy_i = compensatedXy(leaving, old_anchor);
  const Eigen::Vector3d p_w = (*T_w_bi * T_b_c) * (Eigen::Vector3d(xy_i.x(), xy_i.y(), 1.0) / *lambda);
  const Eigen::Vector3d p_ca = (*T_w_ba * T_b_c).inverse() * p_w;
  if (!(p_ca.z() > options_.min_depth_m) || !(p_ca.z() < options_.max_depth_m)) return false;

  WindowBatch& changes = batch.changes();
  for (auto& [kf, obs] : track.observations) {
    if (obs.factor && context_.graph->isActive(*obs.factor)) changes.retire(*obs.factor);
    obs.factor.reset();
  }
  // The depth prior was cast from the leaving anchor's ray: dropped, not re-expressed.
  if (track.depth_prior && context_.graph->isActive(*track.depth_prior)) changes.retire(*track.depth_prior);
  track.depth_prior.reset();
  track.prior_z_m = track.prior_sigma_m = track.prior_gap_s = 0.0;  // feature_log: none at the new anchor
  *lambda = 1.0 / p_ca.z();
  batch.reanchor(featureBlock(id), new_anchor);
  track.observations.erase(leaving);
  track.anchor = new_anchor;
  for (KeyframeId kf : active) {
    if (kf != new_anchor) addFactor(id, track, kf, changes);
  }
  return true;
}

void CameraPlugin::onMarginalize(MarginalizationBatch& batch) {
  const KeyframeId leaving = batch.leaving();
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    Track& track = it->second;
    if (track.has_block && track.anchor == leaving) {
      if (feature_log_) {
        const TrackObservation& a = track.observations.at(leaving);
        const Eigen::Vector2d xy = compensatedXy(leaving, a);
        const double* lambda = context_.states->find(featureBlock(it->first));
        *feature_log_ << it->first << ',' << a.stamp << ',' << xy.x() << ',' << xy.y() << ','
                      << (lambda != nullptr ? *lambda : 0.0) << ',' << track.lambda_made << ','
                      << track.prior_z_m << ',' << track.prior_sigma_m << ',' << track.prior_gap_s << '\n';
      }
      if (!reanchor(it->first, track, batch)) {
        // Marginalised with all its factors, and retired: its later observations would count
        // what the prior holds again.
        batch.marginalize(featureBlock(it->first));
        retired_.insert(it->first);
        it = tracks_.erase(it);
        continue;
      }
    } else {
      track.observations.erase(leaving);
    }
    if (track.observations.empty()) {
      it = tracks_.erase(it);
    } else {
      ++it;
    }
  }
  const auto kf = keyframes_.find(leaving);
  if (kf != keyframes_.end()) {
    if (options_.estimate_dt && options_.dt_mode == OffsetEstimation::kPerKeyframe) {
      const std::string block = state_names::timeOffsetAt(name_, leaving);
      if (context_.states != nullptr) {
        if (const double* x = context_.states->find(block)) last_dt_s_ = x[0];
      }
      batch.marginalize(block);
    }
    keyframes_.erase(kf);
  }
  if (keyframes_.empty()) newest_keyframe_ = kNoKeyframe;
}

std::vector<ReportValue> CameraPlugin::report() const {
  const Pose T = currentTbc();
  std::vector<ReportValue> out;
  out.push_back({name_ + ".extrinsic", {T.p.x(), T.p.y(), T.p.z(), T.q.x(), T.q.y(), T.q.z(), T.q.w()}});
  out.push_back({name_ + ".dt_s", {currentDt()}});
  out.push_back({name_ + ".features", {static_cast<double>(featureCount())}});
  out.push_back({name_ + ".factors_made", {static_cast<double>(factors_made_)}});
  out.push_back({name_ + ".features_made", {static_cast<double>(features_made_)}});
  std::size_t priors = 0;
  for (const auto& [id, track] : tracks_) {
    priors += track.has_block && track.depth_prior && context_.graph != nullptr &&
              context_.graph->isActive(*track.depth_prior);
  }
  out.push_back({name_ + ".depth_priors", {static_cast<double>(priors)}});
  out.push_back({name_ + ".depth_priors_made", {static_cast<double>(depth_priors_made_)}});
  return out;
}

}  // namespace vilog::camera
