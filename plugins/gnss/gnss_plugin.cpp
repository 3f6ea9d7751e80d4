#include "gnss_plugin.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <utility>

#include "gnss_factor.h"
#include "lever_arm_prior.h"
#include "vilog/errors.h"
#include "vilog/pose.h"
#include "vilog/state_names.h"

namespace vilog::gnss {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
// Most fixes kept for the heading alignment after their keyframe left the window.
constexpr std::size_t kMaxAlignmentHistory = 1000;

std::string joinKey(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

std::string fmt(double value, int decimals = 3) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

std::string describe(const GeodeticPoint& p) {
  return "(lat " + fmt(p.lat_deg, 9) + " deg, lon " + fmt(p.lon_deg, 9) + " deg, h " +
         fmt(p.h_m, 3) + " m)";
}

// The same origin, to the kernel's tolerance (GraphManager::declareWorldEnu).
bool sameOrigin(const GeodeticPoint& a, const GeodeticPoint& b) {
  return std::abs(a.lat_deg - b.lat_deg) < 1e-9 && std::abs(a.lon_deg - b.lon_deg) < 1e-9 &&
         std::abs(a.h_m - b.h_m) < 1e-6;
}

double readReal(const YAML::Node& params, const char* key, double fallback,
                const std::string& prefix) {
  const YAML::Node node = params[key];
  if (!node.IsDefined() || node.IsNull()) return fallback;
  if (!node.IsScalar()) throw ConfigError(joinKey(prefix, key), "a number");
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    throw ConfigError(joinKey(prefix, key), "a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(value)) throw ConfigError(joinKey(prefix, key), "a finite number");
  return value;
}

bool readBool(const YAML::Node& params, const char* key, bool fallback, const std::string& prefix) {
  const YAML::Node node = params[key];
  if (!node.IsDefined() || node.IsNull()) return fallback;
  try {
    return node.as<bool>();
  } catch (const YAML::Exception&) {
    throw ConfigError(joinKey(prefix, key), "true or false");
  }
}

void requireRange(double value, double lo, double hi, bool lo_exclusive, const std::string& path,
                  const std::string& what) {
  const bool ok = (lo_exclusive ? value > lo : value >= lo) && value <= hi;
  if (!ok) throw ConfigError(path, what + ", got " + fmt(value, 6));
}

// origin: first_fix | {lat_deg, lon_deg, h_m}.
std::optional<GeodeticPoint> readOrigin(const YAML::Node& params, const std::string& prefix) {
  const YAML::Node node = params["origin"];
  const std::string path = joinKey(prefix, "origin");
  const std::string expected = "first_fix or a map {lat_deg, lon_deg, h_m}";
  if (!node.IsDefined() || node.IsNull()) return std::nullopt;
  if (node.IsScalar()) {
    if (node.Scalar() == "first_fix") return std::nullopt;
    throw ConfigError(path, expected + ", got '" + node.Scalar() + "'");
  }
  if (!node.IsMap()) throw ConfigError(path, expected);
  for (const auto& entry : node) {
    const std::string key = entry.first.as<std::string>();
    if (key != "lat_deg" && key != "lon_deg" && key != "h_m") {
      throw ConfigError(joinKey(path, key), "no such key (origin has lat_deg, lon_deg, h_m)");
    }
  }
  for (const char* key : {"lat_deg", "lon_deg", "h_m"}) {
    if (!node[key].IsDefined()) throw ConfigError(joinKey(path, key), "a number (required)");
  }
  GeodeticPoint origin;
  origin.lat_deg = readReal(node, "lat_deg", 0.0, path);
  origin.lon_deg = readReal(node, "lon_deg", 0.0, path);
  origin.h_m = readReal(node, "h_m", 0.0, path);
  requireRange(origin.lat_deg, -90.0, 90.0, false, joinKey(path, "lat_deg"),
               "a latitude in [-90, 90] deg");
  requireRange(origin.lon_deg, -180.0, 180.0, false, joinKey(path, "lon_deg"),
               "a longitude in [-180, 180] deg");
  requireRange(origin.h_m, -1e5, 1e7, false, joinKey(path, "h_m"), "a height in [-1e5, 1e7] m");
  return origin;
}

}  // namespace

ParamSchema GnssPlugin::parameters() const {
  return {
      ParamSpec::real("rate_hz", "nominal fix rate (informational)")
          .withDefault("1.0")
          .greaterThan(0.0)
          .range(0.0, 1000.0)
          .unit("Hz"),
      ParamSpec::vector("lever_arm", 3, "antenna phase centre in the body (IMU) frame, p_b_antenna")
          .withDefault("[0.0, -0.07, -0.365]")
          .range(-100.0, 100.0)
          .unit("m"),
      ParamSpec::boolean("estimate_lever_arm",
                         "estimate the lever arm as block calib/<sensor>/lever_arm")
          .withDefault("false"),
      ParamSpec::real("lever_arm_sigma_m", "prior standard deviation of an estimated lever arm")
          .withDefault("0.1")
          .greaterThan(0.0)
          .range(0.0, 100.0)
          .unit("m"),
      ParamSpec::real("dt_s", "receiver clock offset: t_true = t_stamp + dt_s")
          .withDefault("0.0")
          .range(-10.0, 10.0)
          .unit("s"),
      ParamSpec::any("origin",
                     "ENU origin: first_fix, or {lat_deg, lon_deg, h_m} (WGS-84, ellipsoidal); "
                     "a receiver that joins a world already ENU takes the world's")
          .withDefault("first_fix"),
      ParamSpec::real("keyframe_tolerance_s",
                      "a keyframe within this of the fix's time is reused, else one is made at it")
          .withDefault("0.005")
          .range(0.0, 1.0)
          .unit("s"),
      ParamSpec::boolean("align_heading",
                         "align the estimator's yaw to ENU from the GNSS track before any factor, "
                         "unless the world is ENU already (then join it); false: declare the "
                         "world ENU at `origin` from the start")
          .withDefault("true"),
      ParamSpec::real("heading_min_track_m", "horizontal track span needed for the alignment")
          .withDefault("20.0")
          .greaterThan(0.0)
          .range(0.0, 1e5)
          .unit("m"),
      ParamSpec::integer("heading_min_fixes", "fixes with keyframes needed for the alignment")
          .withDefault("5")
          .range(3, 100000),
      ParamSpec::real("heading_max_rms_m",
                      "alignment fit RMS above which the worst fix is dropped and the fit redone "
                      "(dead reckoning over the first 20 m drifts by metres)")
          .withDefault("3.0")
          .greaterThan(0.0)
          .range(0.0, 1000.0)
          .unit("m"),
      ParamSpec::real("min_sigma_m", "floor on the fix standard deviation in every direction")
          .withDefault("0.01")
          .range(0.0, 100.0)
          .unit("m"),
  };
}

std::string GnssPlugin::exampleParameters() const {
  return "{lever_arm: [0.0, -0.07, -0.365], dt_s: 0.0, origin: {lat_deg: 30.528, lon_deg: "
         "114.356, h_m: 20.0}, keyframe_tolerance_s: 0.005}";
}

void GnssPlugin::configure(const YAML::Node& params, const PluginContext& context) {
  const std::string& prefix = context.config_path;
  name_ = context.instance.empty() ? "gnss" : context.instance;
  log_ = context.log;
  Options options;
  const YAML::Node lever = params["lever_arm"];
  if (lever.IsDefined() && !lever.IsNull()) {
    if (!lever.IsSequence() || lever.size() != 3) {
      throw ConfigError(joinKey(prefix, "lever_arm"), "a vector of 3 numbers [x, y, z] (m)");
    }
    for (int i = 0; i < 3; ++i) {
      const std::string path = joinKey(prefix, "lever_arm") + "[" + std::to_string(i) + "]";
      const YAML::Node item = lever[i];
      double value = 0.0;
      try {
        value = item.as<double>();
      } catch (const YAML::Exception&) {
        throw ConfigError(path, "a number");
      }
      requireRange(value, -100.0, 100.0, false, path, "a lever arm component in [-100, 100] m");
      options.lever_arm[i] = value;
    }
  }
  options.estimate_lever_arm =
      readBool(params, "estimate_lever_arm", options.estimate_lever_arm, prefix);
  options.lever_arm_sigma_m =
      readReal(params, "lever_arm_sigma_m", options.lever_arm_sigma_m, prefix);
  requireRange(options.lever_arm_sigma_m, 0.0, 100.0, true, joinKey(prefix, "lever_arm_sigma_m"),
               "a standard deviation in (0, 100] m");
  options.dt_s = readReal(params, "dt_s", options.dt_s, prefix);
  requireRange(options.dt_s, -10.0, 10.0, false, joinKey(prefix, "dt_s"),
               "a time offset in [-10, 10] s");
  options.origin = readOrigin(params, prefix);
  options.keyframe_tolerance_s =
      readReal(params, "keyframe_tolerance_s", options.keyframe_tolerance_s, prefix);
  requireRange(options.keyframe_tolerance_s, 0.0, 1.0, false,
               joinKey(prefix, "keyframe_tolerance_s"), "a tolerance in [0, 1] s");
  options.align_heading = readBool(params, "align_heading", options.align_heading, prefix);
  options.heading_min_track_m =
      readReal(params, "heading_min_track_m", options.heading_min_track_m, prefix);
  requireRange(options.heading_min_track_m, 0.0, 1e5, true, joinKey(prefix, "heading_min_track_m"),
               "a distance in (0, 1e5] m");
  const double min_fixes = readReal(params, "heading_min_fixes", options.heading_min_fixes, prefix);
  if (min_fixes != std::floor(min_fixes)) {
    throw ConfigError(joinKey(prefix, "heading_min_fixes"), "an integer");
  }
  requireRange(min_fixes, 3, 100000, false, joinKey(prefix, "heading_min_fixes"),
               "an integer in [3, 100000]");
  options.heading_min_fixes = static_cast<int>(min_fixes);
  options.heading_max_rms_m =
      readReal(params, "heading_max_rms_m", options.heading_max_rms_m, prefix);
  requireRange(options.heading_max_rms_m, 0.0, 1000.0, true, joinKey(prefix, "heading_max_rms_m"),
               "a distance in (0, 1000] m");
  options.min_sigma_m = readReal(params, "min_sigma_m", options.min_sigma_m, prefix);
  requireRange(options.min_sigma_m, 0.0, 100.0, false, joinKey(prefix, "min_sigma_m"),
               "a standard deviation in [0, 100] m");
  const double rate = readReal(params, "rate_hz", 1.0, prefix);
  requireRange(rate, 0.0, 1000.0, true, joinKey(prefix, "rate_hz"), "a rate in (0, 1000] Hz");

  options_ = options;
  dt_ns_ = fromSeconds(options_.dt_s);
  tolerance_ns_ = fromSeconds(options_.keyframe_tolerance_s);
  enu_ = options_.origin ? EnuConverter(*options_.origin) : EnuConverter();
  pending_.clear();
  history_.clear();
  last_stamp_.reset();
  role_ = WorldRole::kWaiting;
  prior_emitted_ = false;
  yaw_rad_ = 0.0;
  fit_rms_m_ = 0.0;
}

void GnssPlugin::warn(const std::string& message) const {
  if (log_ != nullptr) log_->warn(message);
}

void GnssPlugin::info(const std::string& message) const {
  if (log_ != nullptr) log_->info(message);
}

std::string GnssPlugin::leverArmBlock() const { return "calib/" + name_ + "/lever_arm"; }

void GnssPlugin::initialize(const SensorContext& context) {
  context_ = context;
  if (!context.name.empty()) name_ = context.name;
  if (context.log != nullptr) log_ = context.log;
  if (options_.estimate_lever_arm && context_.states != nullptr &&
      context_.states->find(leverArmBlock()) == nullptr) {
    context_.states->create(leverArmBlock(), ManifoldKind::kEuclidean, 3, options_.lever_arm.data(),
                            name_);
  }
  // align_heading: false with a configured origin: the world is ENU from the start.
  syncWorld();
}

void GnssPlugin::syncWorld() {
  if (role_ != WorldRole::kWaiting) return;
  if (context_.graph == nullptr) {
    // No graph to ask (a plugin driven on its own): align_heading: false is taken as said.
    if (!options_.align_heading) role_ = WorldRole::kDeclared;
    return;
  }
  const WorldFrame world = context_.graph->worldFrame();
  if (world.enu) {
    joinWorld(world.origin);
  } else if (!options_.align_heading && enu_.origin()) {
    declareWorld(*enu_.origin());  // first_fix: once the first valid fix has set it
  }
}

void GnssPlugin::declareWorld(const GeodeticPoint& origin) {
  const WorldFrame world = context_.graph->worldFrame();
  if (!world.enu && context_.graph->declareWorldEnu(origin)) {
    role_ = WorldRole::kDeclared;
    info("align_heading: false: the world frame is declared ENU at " + describe(origin));
    return;
  }
  const WorldFrame now = context_.graph->worldFrame();
  if (!now.enu) {
    // Neither declared nor ENU: nothing to join; retried at the next consume() or emit().
    warn("align_heading: false: the graph refused to declare the world ENU at " +
         describe(origin) + "; retrying");
    return;
  }
  joinWorld(now.origin);
}

void GnssPlugin::joinWorld(const GeodeticPoint& world_origin) {
  // Its own origin: configured, or its first fix (when one came already).
  const std::optional<GeodeticPoint> own = options_.origin ? options_.origin : enu_.origin();
  const std::string own_text =
      own ? describe(*own) + (options_.origin ? "" : " (its first fix)") : "its first fix";
  const std::string already = ", but the world frame is ENU at " + describe(world_origin) +
                              " already (another receiver aligned or declared it): this "
                              "receiver joins that origin";
  if (!options_.align_heading && !(own && sameOrigin(*own, world_origin))) {
    warn("align_heading: false declares the world ENU at " + own_text + already);
  } else if (options_.origin && !sameOrigin(*options_.origin, world_origin)) {
    warn("configured origin " + own_text + already);  // a first_fix origin is no claim
  }
  enu_ = EnuConverter(world_origin);
  // The fixes on keyframes already in the window are not used: the world was fitted without
  // them, and all at once beside the aligning receiver's fixes of the same keyframes, the fixes
  // of a receiver whose lever arm is off would split the difference with them, and the policy
  // would cull both receivers' (urban IG 300 s, gnss1's lever arm told 0.6 m off: all 42 fixes
  // of the alignment window culled, GNSS lost for 210 of 299 windows, ATE 126 m; without them
  // 0.023 m). From the next keyframe on, each fix is judged against an estimate that the
  // world's fixes hold already. The fixes still waiting for their keyframe are converted again.
  std::size_t unused = 0;
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (it->keyframe != kNoKeyframe) {
      it = pending_.erase(it);
      ++unused;
      continue;
    }
    it->p_enu = enu_.toEnu(it->geodetic);
    ++it;
  }
  // The antenna positions of fixes whose keyframe left are in the old world frame, and only
  // an alignment of this receiver's own would use them.
  history_.clear();
  role_ = WorldRole::kJoined;
  info("joins the ENU world frame at " + describe(world_origin) +
       ", aligned or declared by another receiver: no alignment of its own; its fixes become "
       "factors from the next keyframe on (" + std::to_string(unused) +
       " on keyframes already in the window not used)");
}

void GnssPlugin::onWorldTransform(const Pose& /*T_new_old*/) {
  // Its own alignment: tryAlign() records it when transformWorld() returns. Once aligned,
  // declared or joined it keeps nothing in world coordinates (its fixes are ENU).
  if (in_transform_ || role_ != WorldRole::kWaiting || context_.graph == nullptr) return;
  const WorldFrame world = context_.graph->worldFrame();
  if (world.enu) joinWorld(world.origin);
}

Eigen::Vector3d GnssPlugin::leverArm() const {
  if (options_.estimate_lever_arm && context_.states != nullptr) {
    const double* l = context_.states->find(leverArmBlock());
    if (l != nullptr) return Eigen::Vector3d(l[0], l[1], l[2]);
  }
  return options_.lever_arm;
}

void GnssPlugin::consume(const MeasurementData& measurement) {
  const GnssFix* fix = std::get_if<GnssFix>(&measurement);
  if (fix == nullptr) {
    throw InputError("gnss sensor '" + name_ + "': a measurement that is not a GNSS fix, at " +
                     formatSeconds(stampOf(measurement)));
  }
  const std::string at = "GNSS fix at " + formatSeconds(fix->stamp) + " dropped: ";
  if (last_stamp_ && fix->stamp < *last_stamp_) {
    warn(at + "its stamp is older than the previous fix's (" + formatSeconds(*last_stamp_) + ")");
    return;
  }
  last_stamp_ = fix->stamp;
  if (fix->status == 0) {
    warn(at + "status 0 (no solution)");
    assignKeyframes();
    return;
  }
  const GeodeticPoint point{fix->lat_deg, fix->lon_deg, fix->h_m};
  if (!EnuConverter::isValid(point)) {
    warn(at + "latitude/longitude/height not finite or out of range");
    assignKeyframes();
    return;
  }
  if (!GnssFactor::squareRootInformation(fix->cov_enu)) {
    warn(at + "its covariance is not finite, symmetric and positive definite");
    assignKeyframes();
    return;
  }
  // Floor the covariance along its principal directions: σ >= min_sigma_m.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 *
                                                     (fix->cov_enu + fix->cov_enu.transpose()));
  const double floor_var = options_.min_sigma_m * options_.min_sigma_m;
  const Eigen::Vector3d values = eig.eigenvalues().cwiseMax(floor_var);
  const Eigen::Matrix3d cov =
      eig.eigenvectors() * values.asDiagonal() * eig.eigenvectors().transpose();
  const std::optional<Eigen::Matrix3d> S =
      GnssFactor::squareRootInformation(0.5 * (cov + cov.transpose()));
  if (!S) {
    warn(at + "its covariance is not positive definite after flooring");
    assignKeyframes();
    return;
  }
  syncWorld();  // the world may be ENU already: then this fix is converted at its origin
  if (!enu_.hasOrigin()) {
    enu_.toEnu(point);  // first_fix: this fix is the origin
    info("ENU origin set to the first fix: lat " + fmt(point.lat_deg, 9) + " deg, lon " +
         fmt(point.lon_deg, 9) + " deg, h " + fmt(point.h_m, 3) + " m");
    syncWorld();  // align_heading: false: the world is declared ENU at it
  }
  const Eigen::Vector3d p_enu = enu_.toEnu(point);
  if (!p_enu.allFinite()) {
    warn(at + "its ENU position is not finite");
    return;
  }
  PendingFix pending;
  pending.stamp = fix->stamp;
  pending.t_true = fix->stamp + dt_ns_;
  pending.geodetic = point;
  pending.p_enu = p_enu;
  pending.sqrt_information = *S;
  pending_.push_back(pending);
  assignKeyframes();
}

void GnssPlugin::assignKeyframes(bool in_emit) {
  if (context_.graph == nullptr || in_request_) return;
  in_request_ = true;  // onKeyframe() may be called from inside requestNavState()
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (it->keyframe != kNoKeyframe) {
      ++it;
      continue;
    }
    const KeyframeId kf = context_.graph->requestNavState(it->t_true, tolerance_ns_);
    if (kf != kNoKeyframe) {
      it->keyframe = kf;
      it->fresh = in_emit;
      ++it;
      continue;
    }
    const std::vector<KeyframeInfo> window = context_.graph->keyframes();
    if (!window.empty() && it->t_true < window.front().stamp) {
      warn("GNSS fix at " + formatSeconds(it->stamp) + " dropped: its time " +
           formatSeconds(it->t_true) + " is before the window (oldest keyframe at " +
           formatSeconds(window.front().stamp) + ")");
      it = pending_.erase(it);
      continue;
    }
    ++it;  // not initialised yet, or the IMU data does not reach t_true yet: retry later
  }
  in_request_ = false;
}

Timestamp GnssPlugin::readyUntil() const {
  Timestamp oldest = kTimestampMax;
  for (const PendingFix& fix : pending_) {
    if (fix.keyframe == kNoKeyframe) oldest = std::min(oldest, fix.t_true);
  }
  return oldest;
}

std::optional<Eigen::Vector3d> GnssPlugin::antennaPosition(KeyframeId kf) const {
  if (context_.states == nullptr) return std::nullopt;
  const double* x = context_.states->find(state_names::navPose(kf));
  if (x == nullptr) return std::nullopt;
  const Pose T_w_b = Pose::fromArray(x);
  return T_w_b * leverArm();
}

bool GnssPlugin::tryAlign() {
  if (role_ != WorldRole::kWaiting) return true;
  if (context_.graph == nullptr || !enu_.origin()) return false;
  constexpr std::size_t kFromHistory = static_cast<std::size_t>(-1);
  std::vector<AlignmentPair> pairs = history_;
  std::vector<std::size_t> sources(history_.size(), kFromHistory);  // pair -> pending_ index
  for (std::size_t i = 0; i < pending_.size(); ++i) {
    const PendingFix& fix = pending_[i];
    if (fix.keyframe == kNoKeyframe || !context_.graph->keyframe(fix.keyframe)) continue;
    const std::optional<Eigen::Vector3d> p_old = antennaPosition(fix.keyframe);
    if (!p_old) continue;
    pairs.push_back(AlignmentPair{*p_old, fix.p_enu});
    sources.push_back(i);
  }
  if (pairs.size() < static_cast<std::size_t>(options_.heading_min_fixes)) return false;
  if (horizontalSpan(pairs) < options_.heading_min_track_m) return false;
  AlignmentOptions alignment;
  alignment.min_pairs = static_cast<std::size_t>(options_.heading_min_fixes);
  alignment.max_rms_m = options_.heading_max_rms_m;
  alignment.min_span_m = options_.heading_min_track_m;
  const std::optional<AlignmentResult> result = alignHeading(pairs, alignment);
  if (!result) {
    if (log_ != nullptr)
      log_->debug("GNSS heading alignment: no fit with RMS <= " + fmt(options_.heading_max_rms_m) +
                  " m over " + std::to_string(pairs.size()) + " fixes yet; waiting for more track");
    return false;
  }
  in_transform_ = true;
  const bool accepted = context_.graph->transformWorld(result->T_enu_old, *enu_.origin());
  in_transform_ = false;
  if (!accepted) {
    const WorldFrame world = context_.graph->worldFrame();
    if (world.enu) {  // aligned or declared by another receiver since this one last looked
      joinWorld(world.origin);
      return true;
    }
    warn("GNSS heading alignment: the graph refused the world transform (yaw " +
         fmt(result->yaw_rad * kRadToDeg) + " deg); retrying at the next window");
    return false;
  }
  role_ = WorldRole::kAligned;
  yaw_rad_ = result->yaw_rad;
  fit_rms_m_ = result->rms_m;
  info("GNSS heading aligned: yaw " + fmt(yaw_rad_ * kRadToDeg, 4) + " deg, translation [" +
       fmt(result->T_enu_old.p.x()) + ", " + fmt(result->T_enu_old.p.y()) + ", " +
       fmt(result->T_enu_old.p.z()) + "] m, fit RMS " + fmt(fit_rms_m_, 4) + " m over " +
       std::to_string(result->used.size()) + " fixes (" + std::to_string(result->rejected.size()) +
       " rejected)");
  // The fixes the fit rejected are inconsistent with the track: drop them (outliers).
  std::vector<bool> rejected(pending_.size(), false);
  for (std::size_t index : result->rejected) {
    if (sources[index] != kFromHistory) rejected[sources[index]] = true;
  }
  std::deque<PendingFix> kept;
  for (std::size_t i = 0; i < pending_.size(); ++i) {
    if (rejected[i]) {
      warn("GNSS fix at " + formatSeconds(pending_[i].stamp) +
           " dropped: rejected as an outlier by the heading alignment");
    } else {
      kept.push_back(pending_[i]);
    }
  }
  pending_ = std::move(kept);
  history_.clear();
  return true;
}

void GnssPlugin::emit(WindowBatch& batch) {
  // Fixes that got their keyframe in an earlier call can become factors now.
  for (PendingFix& fix : pending_) fix.fresh = false;
  assignKeyframes(/*in_emit=*/true);
  if (options_.estimate_lever_arm && !prior_emitted_ && context_.states != nullptr &&
      context_.states->find(leverArmBlock()) != nullptr) {
    batch.add(std::make_shared<LeverArmPrior>(leverArmBlock(), options_.lever_arm,
                                              options_.lever_arm_sigma_m));
    prior_emitted_ = true;
  }
  syncWorld();
  if (role_ == WorldRole::kWaiting && !tryAlign()) return;
  const std::optional<std::string> lever_block =
      options_.estimate_lever_arm ? std::optional<std::string>(leverArmBlock()) : std::nullopt;
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (it->keyframe == kNoKeyframe || it->fresh) {
      ++it;
      continue;
    }
    const std::string block = state_names::navPose(it->keyframe);
    if (context_.graph == nullptr || !context_.graph->keyframe(it->keyframe) ||
        context_.states == nullptr || context_.states->find(block) == nullptr) {
      warn("GNSS fix at " + formatSeconds(it->stamp) + " dropped: its keyframe " +
           std::to_string(it->keyframe) + " is no longer in the window");
      it = pending_.erase(it);
      continue;
    }
    batch.add(std::make_shared<GnssFactor>(it->keyframe, block, it->p_enu, it->sqrt_information,
                                           options_.lever_arm, lever_block));
    it = pending_.erase(it);
  }
}

void GnssPlugin::onMarginalize(MarginalizationBatch& batch) {
  const KeyframeId leaving = batch.leaving();
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (it->keyframe != leaving) {
      ++it;
      continue;
    }
    if (role_ == WorldRole::kWaiting) {
      // Its pose leaves the window: keep what the alignment needs, the pair itself.
      if (const std::optional<Eigen::Vector3d> p_old = antennaPosition(leaving)) {
        history_.push_back(AlignmentPair{*p_old, it->p_enu});
        // Bounded (a long static start): the oldest pairs go first.
        if (history_.size() > kMaxAlignmentHistory) history_.erase(history_.begin());
      }
    } else {
      warn("GNSS fix at " + formatSeconds(it->stamp) + " dropped: its keyframe " +
           std::to_string(leaving) + " left the window before the factor was emitted");
    }
    it = pending_.erase(it);
  }
}

std::vector<ReportValue> GnssPlugin::report() const {
  std::vector<ReportValue> values;
  if (enu_.origin()) {
    const GeodeticPoint& o = *enu_.origin();
    values.push_back({name_ + ".origin", {o.lat_deg, o.lon_deg, o.h_m}});
  }
  values.push_back({name_ + ".heading_aligned", {headingAligned() ? 1.0 : 0.0}});
  values.push_back({name_ + ".joined_world", {joinedWorld() ? 1.0 : 0.0}});
  if (role_ == WorldRole::kAligned) {
    values.push_back({name_ + ".heading_yaw_deg", {yaw_rad_ * kRadToDeg}});
    values.push_back({name_ + ".heading_fit_rms_m", {fit_rms_m_}});
  }
  if (options_.estimate_lever_arm) {
    const Eigen::Vector3d l = leverArm();
    values.push_back({name_ + ".lever_arm", {l.x(), l.y(), l.z()}});
  }
  return values;
}

}  // namespace vilog::gnss
