#include "imu_plugin.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "vilog/errors.h"
#include "vilog/state_names.h"
#include "zero_rotation_factor.h"
#include "zero_velocity_factor.h"

namespace vilog::imu {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

std::string num(double v) {
  std::ostringstream out;
  out.precision(15);
  out << v;
  return out.str();
}

std::string join(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

double real(const YAML::Node& node, const std::string& key, double fallback) {
  const YAML::Node v = node[key];
  return v && !v.IsNull() ? v.as<double>() : fallback;
}

Eigen::VectorXd vec(const YAML::Node& node, const std::string& key, int size,
                    const std::string& path) {
  const YAML::Node v = node[key];
  Eigen::VectorXd out = Eigen::VectorXd::Zero(size);
  if (!v || v.IsNull()) return out;
  if (!v.IsSequence() || static_cast<int>(v.size()) != size) {
    throw ConfigError(join(path, key), "a list of " + std::to_string(size) + " numbers");
  }
  for (int i = 0; i < size; ++i) out[i] = v[i].as<double>();
  return out;
}

bool boolean(const YAML::Node& node, const std::string& key, bool fallback,
             const std::string& path) {
  const YAML::Node v = node[key];
  if (!v || v.IsNull()) return fallback;
  try {
    return v.as<bool>();
  } catch (const YAML::Exception&) {
    throw ConfigError(join(path, key), "true or false");
  }
}

}  // namespace

ImuPlugin::ImuPlugin() : propagator_(std::make_shared<ImuPropagator>()) {}
ImuPlugin::~ImuPlugin() = default;

ParamSchema ImuPlugin::parameters() const {
  const ImuNoise n;
  const StaticInitializer::Options s;
  const Options o;
  return {
      ParamSpec::real("rate_hz", "nominal sample rate (gaps longer than 5 periods are logged)")
          .range(0.0, 100000.0).greaterThan(0.0).unit("Hz"),
      ParamSpec::map(
          "noise", "noise model, in the units of Kalibr's imu.yaml",
          {ParamSpec::real("gyroscope_noise_density", "gyro white noise")
               .withDefault(num(n.gyroscope_noise_density)).range(0.0, 1.0).greaterThan(0.0)
               .unit("rad/s/sqrt(Hz)"),
           ParamSpec::real("accelerometer_noise_density", "accelerometer white noise")
               .withDefault(num(n.accelerometer_noise_density)).range(0.0, 10.0).greaterThan(0.0)
               .unit("m/s^2/sqrt(Hz)"),
           ParamSpec::real("gyroscope_random_walk", "gyro bias random walk")
               .withDefault(num(n.gyroscope_random_walk)).range(0.0, 1.0).greaterThan(0.0)
               .unit("rad/s^2/sqrt(Hz)"),
           ParamSpec::real("accelerometer_random_walk", "accelerometer bias random walk")
               .withDefault(num(n.accelerometer_random_walk)).range(0.0, 10.0).greaterThan(0.0)
               .unit("m/s^3/sqrt(Hz)")}),
      ParamSpec::map(
          "static_init", "detection of the static start (when no initial_state is given)",
          {ParamSpec::real("min_duration_s", "length of the static window")
               .withDefault(num(s.min_duration_s)).range(0.0, 60.0).greaterThan(0.0).unit("s"),
           ParamSpec::real("max_gyro_std", "largest per-axis gyro standard deviation at rest")
               .withDefault(num(s.max_gyro_std)).range(0.0, 1.0).greaterThan(0.0).unit("rad/s"),
           ParamSpec::real("max_accel_std", "largest per-axis accelerometer std at rest")
               .withDefault(num(s.max_accel_std)).range(0.0, 10.0).greaterThan(0.0).unit("m/s^2"),
           ParamSpec::real("max_wait_s", "no static window after this much data: an input error")
               .withDefault(num(s.max_wait_s)).range(0.0, 3600.0).greaterThan(0.0).unit("s")}),
      ParamSpec::map(
          "zero_velocity",
          "zero-velocity updates on the keyframes of the static start, until motion is detected",
          {ParamSpec::boolean("enabled", "hold the velocity at zero while the platform rests")
               .withDefault(o.zero_velocity.enabled ? "true" : "false"),
           ParamSpec::real("sigma_mps", "standard deviation of the zero velocity")
               .withDefault(num(o.zero_velocity.sigma_mps)).range(0.0, 10.0).greaterThan(0.0)
               .unit("m/s"),
           ParamSpec::real("sigma_rad", "standard deviation of the zero rotation between keyframes at rest")
               .withDefault(num(o.zero_velocity.sigma_rad)).range(0.0, 1.0).greaterThan(0.0)
               .unit("rad"),
           ParamSpec::real("window_s", "averaging window of the motion detector")
               .withDefault(num(o.zero_velocity.detector.window_s)).range(0.0, 10.0)
               .greaterThan(0.0).unit("s"),
           ParamSpec::real("max_accel_change",
                           "mean specific force further than this from the rest value: motion")
               .withDefault(num(o.zero_velocity.detector.max_accel_change)).range(0.0, 10.0)
               .greaterThan(0.0).unit("m/s^2"),
           ParamSpec::real("max_gyro_change", "mean gyro further than this from its rest value: motion")
               .withDefault(num(o.zero_velocity.detector.max_gyro_change)).range(0.0, 1.0)
               .greaterThan(0.0).unit("rad/s")}),
      ParamSpec::map(
          "initial_state", "the state at the first IMU reading, instead of static detection",
          {ParamSpec::vector("p", 3, "position in w").withDefault("[0, 0, 0]").unit("m"),
           ParamSpec::vector("q", 4, "orientation q_w_b, [x, y, z, w] (unit)").withDefault("[0, 0, 0, 1]"),
           ParamSpec::vector("v", 3, "velocity in w").withDefault("[0, 0, 0]").unit("m/s"),
           ParamSpec::vector("bias_accel", 3, "accelerometer bias").withDefault("[0, 0, 0]")
               .unit("m/s^2"),
           ParamSpec::vector("bias_gyro", 3, "gyro bias").withDefault("[0, 0, 0]").unit("rad/s")})
          .nullable(),
      ParamSpec::map(
          "reintegrate_bias_threshold",
          "re-integrate a factor when a bias moved further than this from its linearisation point",
          {ParamSpec::real("accel", "largest accelerometer bias change")
               .withDefault(num(o.reintegrate_accel)).range(0.0, 10.0).greaterThan(0.0)
               .unit("m/s^2"),
           ParamSpec::real("gyro", "largest gyro bias change")
               .withDefault(num(o.reintegrate_gyro)).range(0.0, 1.0).greaterThan(0.0)
               .unit("rad/s")}),
      ParamSpec::map(
          "initial_sigma", "standard deviations of the prior on the first keyframe",
          {ParamSpec::real("position_m", "").withDefault(num(o.prior.position_m))
               .range(0.0, 1e6).greaterThan(0.0).unit("m"),
           ParamSpec::real("roll_pitch_deg", "loose: gravity observes the tilt")
               .withDefault(num(o.prior.roll_pitch_rad / kDegToRad)).range(0.0, 180.0)
               .greaterThan(0.0).unit("deg"),
           ParamSpec::real("yaw_deg", "").withDefault(num(o.prior.yaw_rad / kDegToRad))
               .range(0.0, 360.0).greaterThan(0.0).unit("deg"),
           ParamSpec::real("velocity_mps", "").withDefault(num(o.prior.velocity_mps))
               .range(0.0, 1e3).greaterThan(0.0).unit("m/s"),
           ParamSpec::real("bias_accel", "").withDefault(num(o.prior.bias_accel))
               .range(0.0, 10.0).greaterThan(0.0).unit("m/s^2"),
           ParamSpec::real("bias_gyro", "").withDefault(num(o.prior.bias_gyro))
               .range(0.0, 1.0).greaterThan(0.0).unit("rad/s")}),
  };
}

std::string ImuPlugin::exampleParameters() const {
  return "{rate_hz: 200, noise: {gyroscope_noise_density: 1.6968e-4, "
         "accelerometer_noise_density: 2.0e-3, gyroscope_random_walk: 1.9393e-5, "
         "accelerometer_random_walk: 3.0e-3}, static_init: {min_duration_s: 1.0}}";
}

void ImuPlugin::configure(const YAML::Node& params, const PluginContext& context) {
  config_path_ = context.config_path;
  name_ = context.instance.empty() ? "imu" : context.instance;
  log_ = context.log;
  Options o;
  auto positive = [&](const YAML::Node& node, const std::string& key, double fallback,
                      const std::string& path, double hi) {
    double v = fallback;
    try {
      v = real(node, key, fallback);
    } catch (const YAML::Exception&) {
      throw ConfigError(join(path, key), "a number");
    }
    if (!(v > 0.0) || !(v <= hi)) {
      throw ConfigError(join(path, key), "a number in (0, " + num(hi) + "], got " + num(v));
    }
    return v;
  };
  if (params["rate_hz"] && !params["rate_hz"].IsNull()) {
    o.rate_hz = positive(params, "rate_hz", 0.0, config_path_, 100000.0);
  }
  const YAML::Node noise = params["noise"];
  const std::string noise_path = join(config_path_, "noise");
  o.noise.gyroscope_noise_density =
      positive(noise, "gyroscope_noise_density", o.noise.gyroscope_noise_density, noise_path, 1.0);
  o.noise.accelerometer_noise_density = positive(
      noise, "accelerometer_noise_density", o.noise.accelerometer_noise_density, noise_path, 10.0);
  o.noise.gyroscope_random_walk =
      positive(noise, "gyroscope_random_walk", o.noise.gyroscope_random_walk, noise_path, 1.0);
  o.noise.accelerometer_random_walk = positive(
      noise, "accelerometer_random_walk", o.noise.accelerometer_random_walk, noise_path, 10.0);

  const YAML::Node si = params["static_init"];
  const std::string si_path = join(config_path_, "static_init");
  o.static_init.min_duration_s =
      positive(si, "min_duration_s", o.static_init.min_duration_s, si_path, 60.0);
  o.static_init.max_gyro_std = positive(si, "max_gyro_std", o.static_init.max_gyro_std, si_path, 1.0);
  o.static_init.max_accel_std =
      positive(si, "max_accel_std", o.static_init.max_accel_std, si_path, 10.0);
  o.static_init.max_wait_s = positive(si, "max_wait_s", o.static_init.max_wait_s, si_path, 3600.0);
  o.static_init.config_path = config_path_;

  const YAML::Node zv = params["zero_velocity"];
  const std::string zv_path = join(config_path_, "zero_velocity");
  o.zero_velocity.enabled = boolean(zv, "enabled", o.zero_velocity.enabled, zv_path);
  o.zero_velocity.sigma_mps = positive(zv, "sigma_mps", o.zero_velocity.sigma_mps, zv_path, 10.0);
  o.zero_velocity.sigma_rad = positive(zv, "sigma_rad", o.zero_velocity.sigma_rad, zv_path, 1.0);
  MotionOnsetDetector::Options& detector = o.zero_velocity.detector;
  detector.window_s = positive(zv, "window_s", detector.window_s, zv_path, 10.0);
  detector.max_accel_change =
      positive(zv, "max_accel_change", detector.max_accel_change, zv_path, 10.0);
  detector.max_gyro_change = positive(zv, "max_gyro_change", detector.max_gyro_change, zv_path, 1.0);
  detector.max_accel_std = o.static_init.max_accel_std;
  detector.max_gyro_std = o.static_init.max_gyro_std;

  const YAML::Node init = params["initial_state"];
  if (init && !init.IsNull()) {
    const std::string path = join(config_path_, "initial_state");
    if (!init.IsMap()) throw ConfigError(path, "a map {p, q, v, bias_accel, bias_gyro}");
    NavState s;
    s.p_w_b = vec(init, "p", 3, path);
    Eigen::VectorXd q = vec(init, "q", 4, path);
    if (!init["q"]) q << 0.0, 0.0, 0.0, 1.0;
    if (!q.allFinite() || std::fabs(q.norm() - 1.0) > 1e-3) {
      throw ConfigError(join(path, "q"), "a unit quaternion [x, y, z, w] (norm within 1e-3 of 1)");
    }
    s.q_w_b = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized();
    s.v_w = vec(init, "v", 3, path);
    s.bias_accel = vec(init, "bias_accel", 3, path);
    s.bias_gyro = vec(init, "bias_gyro", 3, path);
    o.initial_state = s;
  }

  const YAML::Node rb = params["reintegrate_bias_threshold"];
  const std::string rb_path = join(config_path_, "reintegrate_bias_threshold");
  o.reintegrate_accel = positive(rb, "accel", o.reintegrate_accel, rb_path, 10.0);
  o.reintegrate_gyro = positive(rb, "gyro", o.reintegrate_gyro, rb_path, 1.0);

  const YAML::Node ps = params["initial_sigma"];
  const std::string ps_path = join(config_path_, "initial_sigma");
  o.prior.position_m = positive(ps, "position_m", o.prior.position_m, ps_path, 1e6);
  o.prior.roll_pitch_rad =
      positive(ps, "roll_pitch_deg", o.prior.roll_pitch_rad / kDegToRad, ps_path, 180.0) *
      kDegToRad;
  o.prior.yaw_rad = positive(ps, "yaw_deg", o.prior.yaw_rad / kDegToRad, ps_path, 360.0) * kDegToRad;
  o.prior.velocity_mps = positive(ps, "velocity_mps", o.prior.velocity_mps, ps_path, 1e3);
  o.prior.bias_accel = positive(ps, "bias_accel", o.prior.bias_accel, ps_path, 10.0);
  o.prior.bias_gyro = positive(ps, "bias_gyro", o.prior.bias_gyro, ps_path, 1.0);

  options_ = o;
  propagator_->setNoise(o.noise);
  if (!o.initial_state) initializer_.emplace(o.static_init);
}

void ImuPlugin::initialize(const SensorContext& context) {
  context_ = context;
  if (!context.name.empty()) name_ = context.name;
  if (context.log != nullptr) log_ = context.log;
  propagator_->setStates(context.states);
  if (context.services != nullptr) context.services->offer(ImuPropagation::kName, propagator_);
}

void ImuPlugin::warn(const std::string& message) const {
  if (log_ != nullptr) log_->warn(message);
}

void ImuPlugin::consume(const MeasurementData& measurement) {
  const ImuSample* sample = std::get_if<ImuSample>(&measurement);
  if (sample == nullptr) {
    warn("dropped a measurement that is not an IMU reading at t = " +
         formatSeconds(stampOf(measurement)) + " s");
    return;
  }
  if (!sample->gyro_b.allFinite() || !sample->accel_b.allFinite()) {
    warn("dropped the IMU reading at t = " + formatSeconds(sample->stamp) +
         " s: it is not finite (NaN or Inf)");
    return;
  }
  if (last_stamp_ && sample->stamp <= *last_stamp_) {
    warn("dropped the IMU reading at t = " + formatSeconds(sample->stamp) +
         " s: not after the previous one at t = " + formatSeconds(*last_stamp_) + " s");
    return;
  }
  if (last_stamp_ && options_.rate_hz &&
      toSeconds(sample->stamp - *last_stamp_) > 5.0 / *options_.rate_hz) {
    warn("gap in the IMU data: " + formatSeconds(*last_stamp_) + " s to " +
         formatSeconds(sample->stamp) + " s (integrated across)");
  }
  last_stamp_ = sample->stamp;
  ImuBuffer& buffer = propagator_->buffer();
  buffer.push(*sample);
  if (onset_) onset_->add(*sample);
  if (!propagator_->initialized()) {
    if (options_.initial_state) {
      propagator_->setInitialState(sample->stamp, *options_.initial_state);
    } else if (initializer_ && initializer_->add(*sample)) {
      propagator_->setInitialState(initializer_->stamp(), initializer_->state());
      if (options_.zero_velocity.enabled) {
        onset_.emplace(options_.zero_velocity.detector, initializer_->meanAccel(),
                       initializer_->meanGyro(), initializer_->stamp());
      }
      if (log_ != nullptr) {
        log_->info("static start detected; initial state at t = " +
                   formatSeconds(initializer_->stamp()) + " s");
      }
    }
    buffer.dropBefore(sample->stamp);
  }
}

Timestamp ImuPlugin::readyUntil() const {
  return last_stamp_ ? *last_stamp_ : std::numeric_limits<Timestamp>::min();
}

void ImuPlugin::onKeyframe(const KeyframeInfo& keyframe) { propagator_->addKeyframe(keyframe); }

std::shared_ptr<const ImuFactor> ImuPlugin::makeFactor(const KeyframeInfo& a,
                                                       const KeyframeInfo& b) const {
  if (b.stamp <= a.stamp) return nullptr;
  const auto state = propagator_->keyframeState(a.id);
  if (!state) return nullptr;
  auto pre = propagator_->buffer().preintegrate(a.stamp, b.stamp, options_.noise,
                                                state->bias_accel, state->bias_gyro);
  if (!pre) return nullptr;
  try {
    return std::make_shared<ImuFactor>(a.id, b.id, *pre);
  } catch (const std::invalid_argument& e) {  // a degenerate (near-empty) interval
    warn(e.what());
    return nullptr;
  }
}

void ImuPlugin::emit(WindowBatch& batch) {
  const std::vector<KeyframeInfo>& kfs = propagator_->keyframes();
  std::set<std::pair<KeyframeId, KeyframeId>> pairs;
  for (std::size_t k = 1; k < kfs.size(); ++k) pairs.insert({kfs[k - 1].id, kfs[k].id});

  for (auto it = edges_.begin(); it != edges_.end();) {
    if (context_.graph != nullptr && !context_.graph->isActive(it->second.id)) {
      removed_.insert(it->first);  // taken out by the kernel: never re-added
      it = edges_.erase(it);
    } else if (pairs.count(it->first) == 0) {  // a keyframe was inserted inside the pair
      batch.retire(it->second.id);
      it = edges_.erase(it);
    } else {
      ++it;
    }
  }

  for (auto& [pair, edge] : edges_) {
    const auto state = propagator_->keyframeState(pair.first);
    if (!state) continue;
    const Preintegration& pre = edge.factor->preintegration();
    if (!pre.biasMovedBeyond(state->bias_accel, state->bias_gyro, options_.reintegrate_accel,
                             options_.reintegrate_gyro)) {
      continue;
    }
    Preintegration again = pre;
    again.reintegrate(state->bias_accel, state->bias_gyro);
    auto factor = std::make_shared<const ImuFactor>(pair.first, pair.second, again);
    batch.retire(edge.id);
    edge.id = batch.add(factor);
    edge.factor = factor;
    ++reintegrations_;
  }

  for (std::size_t k = 1; k < kfs.size(); ++k) {
    const std::pair<KeyframeId, KeyframeId> pair{kfs[k - 1].id, kfs[k].id};
    if (edges_.count(pair) != 0 || removed_.count(pair) != 0) continue;
    auto factor = makeFactor(kfs[k - 1], kfs[k]);
    if (!factor) {
      if (kfs[k].stamp <= kfs[k - 1].stamp || propagator_->buffer().covers(kfs[k - 1].stamp, kfs[k].stamp)) {
        warn("no IMU factor between keyframes " + std::to_string(pair.first) + " and " +
             std::to_string(pair.second) + " (t = " + formatSeconds(kfs[k - 1].stamp) + " s, " +
             formatSeconds(kfs[k].stamp) + " s)");
      }
      continue;
    }
    edges_[pair] = Edge{batch.add(factor), factor};
  }

  emitZeroVelocity(kfs, batch);

  if (!prior_added_ && !kfs.empty()) {
    if (const auto mean = propagator_->keyframeState(kfs.front().id)) {
      batch.add(std::make_shared<const ImuPriorFactor>(kfs.front().id, *mean, options_.prior));
      prior_added_ = true;
    }
  }
}

void ImuPlugin::emitZeroVelocity(const std::vector<KeyframeInfo>& keyframes, WindowBatch& batch) {
  if (!onset_) return;
  for (const KeyframeInfo& k : keyframes) {
    if (zero_velocity_decided_.count(k.id) != 0) continue;
    if (onset_->atRest(k.stamp)) {
      batch.add(std::make_shared<const ZeroVelocityFactor>(k.id, options_.zero_velocity.sigma_mps));
      zero_velocity_decided_.insert(k.id);
      at_rest_.insert(k.id);
      ++zero_velocity_added_;
    } else if (onset_->onset() || k.stamp < onset_->restFrom()) {
      zero_velocity_decided_.insert(k.id);  // moving (or before the rest): never
    }
    // else: the readings around it are not in yet; decided at a later window.
  }
  for (std::size_t k = 1; k < keyframes.size(); ++k) {
    const std::pair<KeyframeId, KeyframeId> pair{keyframes[k - 1].id, keyframes[k].id};
    if (at_rest_.count(pair.first) == 0 || at_rest_.count(pair.second) == 0 ||
        !zero_rotation_pairs_.insert(pair).second) {
      continue;
    }
    batch.add(std::make_shared<const ZeroRotationFactor>(pair.first, pair.second,
                                                         options_.zero_velocity.sigma_rad));
  }
}

std::optional<Timestamp> ImuPlugin::motionOnset() const {
  if (!onset_) return std::nullopt;
  return onset_->onset();
}

void ImuPlugin::onMarginalize(MarginalizationBatch& batch) {
  const KeyframeId leaving = batch.leaving();
  propagator_->removeKeyframe(leaving);
  zero_velocity_decided_.erase(leaving);
  at_rest_.erase(leaving);
  for (auto it = zero_rotation_pairs_.begin(); it != zero_rotation_pairs_.end();) {
    it = it->first == leaving || it->second == leaving ? zero_rotation_pairs_.erase(it) : std::next(it);
  }
  for (auto it = edges_.begin(); it != edges_.end();) {
    if (it->first.first == leaving || it->first.second == leaving) {
      it = edges_.erase(it);  // the kernel marginalises it with the keyframe
    } else {
      ++it;
    }
  }
  const auto& kfs = propagator_->keyframes();
  if (!kfs.empty()) propagator_->buffer().dropBefore(kfs.front().stamp);
}

std::vector<ReportValue> ImuPlugin::report() const {
  const auto& kfs = propagator_->keyframes();
  if (kfs.empty()) return {};
  const auto state = propagator_->keyframeState(kfs.back().id);
  if (!state) return {};
  const Eigen::Vector3d& ba = state->bias_accel;
  const Eigen::Vector3d& bg = state->bias_gyro;
  std::vector<ReportValue> values = {{name_ + ".bias_accel", {ba.x(), ba.y(), ba.z()}},
                                     {name_ + ".bias_gyro", {bg.x(), bg.y(), bg.z()}}};
  if (const std::optional<Timestamp> onset = motionOnset()) {
    values.push_back({name_ + ".motion_onset_s", {toSeconds(*onset)}});
  }
  return values;
}

std::map<std::pair<KeyframeId, KeyframeId>, FactorId> ImuPlugin::factorIds() const {
  std::map<std::pair<KeyframeId, KeyframeId>, FactorId> out;
  for (const auto& [pair, edge] : edges_) out[pair] = edge.id;
  return out;
}

}  // namespace vilog::imu
