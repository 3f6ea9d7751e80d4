#include "vilog/conformance/sensor_checks.h"

#include <spdlog/spdlog.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <GeographicLib/Geocentric.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>
#include <utility>

#include "config/config_loader.h"
#include "graph/factor_cost_function.h"
#include "graph/graph_manager.h"
#include "input_faults.h"
#include "pipeline/estimator_run.h"
#include "pipeline/run_assembly.h"
#include "state/state_registry.h"
#include "truth_trajectory.h"
#include "vilog/conformance/factor_checks.h"
#include "vilog/errors.h"
#include "vilog/so3.h"
#include "vilog/state_names.h"

namespace vilog::conformance {
namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxDetails = 20;

// The factor checks of checkFactor() the sensor checks aggregate, in report order.
const char* const kFactorChecks[] = {"blocks",       "finite",        "outputs_written",
                                     "residual_dim", "same_residual", "zero_residual",
                                     "jacobians"};

std::string seconds(Timestamp t) { return formatSeconds(t) + " s"; }

std::string hex(std::uint64_t v) {
  char buffer[24];
  std::snprintf(buffer, sizeof(buffer), "%016llx", static_cast<unsigned long long>(v));
  return buffer;
}

// FNV-1a over bytes: the digest of one evaluation's outputs.
struct Hash {
  std::uint64_t value = 1469598103934665603ull;
  void add(const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      value ^= bytes[i];
      value *= 1099511628211ull;
    }
  }
};

// One check aggregated over every factor (or every observation) of a run.
struct Tally {
  int passed = 0;
  int failed = 0;
  int skipped = 0;
  std::string skip_reason;
  std::vector<std::string> failures;
  std::vector<std::string> first_failure_details;

  void pass() { ++passed; }
  void skip(const std::string& reason) {
    if (skipped++ == 0) skip_reason = reason;
  }
  void fail(const std::string& line, const std::vector<std::string>& details = {}) {
    if (failed++ == 0) first_failure_details = details;
    if (failures.size() < kMaxDetails) failures.push_back(line);
  }
};

// The truth a source gives beyond its ground-truth poses: its truth.yaml (written by
// writeExtras(): the simulator's, docs/dataset_format.md), read as the simulator writes it:
//   noise: false                       the data is noise-free (and bias-free);
//   origin: {lat_deg, lon_deg, h_m}    the ENU origin of the ground truth;
//   sensors: {<name>: {T_b_c | T_b_l: {p, q}, dt_s, lever_arm}}   the true calibration.
struct SourceTruth {
  TruthTrajectory trajectory;
  std::optional<GeodeticPoint> origin;
  YAML::Node sensors;
  // Why the residual at the truth is not checked (empty: it is).
  std::string no_zero_residual;
};

YAML::Node child(const YAML::Node& map, const std::string& key) {
  if (!map || !map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  for (YAML::const_iterator it = map.begin(); it != map.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

std::optional<std::vector<double>> numbers(const YAML::Node& node, std::size_t size) {
  if (!node || !node.IsSequence() || node.size() != size) return std::nullopt;
  std::vector<double> out;
  try {
    for (const YAML::Node& item : node) out.push_back(item.as<double>());
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
  for (double v : out) {
    if (!std::isfinite(v)) return std::nullopt;
  }
  return out;
}

// ENU at `origin` ← ECEF: the rotation, and the origin in ECEF.
void enuFrame(const GeodeticPoint& origin, Eigen::Matrix3d& R_enu_ecef, Eigen::Vector3d& o_ecef) {
  GeographicLib::Geocentric::WGS84().Forward(origin.lat_deg, origin.lon_deg, origin.h_m, o_ecef.x(),
                                             o_ecef.y(), o_ecef.z());
  const double phi = origin.lat_deg * M_PI / 180.0;
  const double lambda = origin.lon_deg * M_PI / 180.0;
  const double sp = std::sin(phi), cp = std::cos(phi), sl = std::sin(lambda), cl = std::cos(lambda);
  R_enu_ecef << -sl, cl, 0.0, -sp * cl, -sp * sl, cp, cp * cl, cp * sl, sp;
}

// T_a_b between the ENU frames at two origins (a rigid transform through ECEF).
Pose enuToEnu(const GeodeticPoint& a, const GeodeticPoint& b) {
  Eigen::Matrix3d R_a_ecef, R_b_ecef;
  Eigen::Vector3d o_a, o_b;
  enuFrame(a, R_a_ecef, o_a);
  enuFrame(b, R_b_ecef, o_b);
  const Eigen::Matrix3d R_a_b = R_a_ecef * R_b_ecef.transpose();
  return Pose(R_a_ecef * (o_b - o_a), Eigen::Quaterniond(R_a_b).normalized());
}

class FixtureRun;

// The WindowBatch a sensor under the kit's proxy gets: forwards every call to the kernel's batch
// and remembers what was added.
class RecordingBatch final : public WindowBatch {
 public:
  RecordingBatch(WindowBatch& inner, FixtureRun& run, std::string sensor, bool tested)
      : inner_(inner), run_(run), sensor_(std::move(sensor)), tested_(tested) {}
  FactorId add(std::shared_ptr<const Factor> factor) override;
  void retire(FactorId id) override { inner_.retire(id); }
  std::vector<std::pair<FactorId, std::shared_ptr<const Factor>>>& added() { return added_; }

 private:
  WindowBatch& inner_;
  FixtureRun& run_;
  std::string sensor_;
  bool tested_;
  std::vector<std::pair<FactorId, std::shared_ptr<const Factor>>> added_;
};

class RecordingMarginalization final : public MarginalizationBatch {
 public:
  RecordingMarginalization(MarginalizationBatch& inner, FixtureRun& run, const std::string& sensor,
                           bool tested)
      : inner_(inner), run_(run), changes_(inner.changes(), run, sensor, tested) {}
  KeyframeId leaving() const override { return inner_.leaving(); }
  void marginalize(const std::string& block) override { inner_.marginalize(block); }
  void reanchor(const std::string& block, KeyframeId new_anchor) override;
  WindowBatch& changes() override { return changes_; }
  RecordingBatch& recorded() { return changes_; }

 private:
  MarginalizationBatch& inner_;
  FixtureRun& run_;
  RecordingBatch changes_;
};

// One run of the fixture: what the proxies saw, and the checks made as they saw it.
class FixtureRun {
 public:
  FixtureRun(const std::set<std::string>& tested, const FactorCheckOptions& factor_options,
             std::shared_ptr<SourcePlugin> source, fs::path extras_dir,
             std::optional<InputFault> fault)
      : tested_(tested),
        factor_options_(factor_options),
        source_(std::move(source)),
        extras_dir_(std::move(extras_dir)),
        fault_(fault) {}

  bool tested(const std::string& sensor) const { return tested_.count(sensor) != 0; }

  /// The bad input this run hands the sensors under test (none: the fixture as it is).
  const std::optional<InputFault>& fault() const { return fault_; }

  /// A bad copy was handed to `sensor` (kind fault()): it was dropped or kept without a word
  /// (`error` empty), refused with an InputError (`error` its message, `clear` true), or it
  /// threw something else (`clear` false: a defect).
  void badInput(const std::string& sensor, Timestamp stamp, const std::string& error, bool clear) {
    if (error.empty()) {
      ++bad_absorbed_;
      bad_input_.pass();
    } else if (clear) {
      ++bad_refused_;
      bad_input_.pass();
    } else {
      bad_input_.fail(sensor + " consume() of the bad copy at " + seconds(stamp) +
                      " threw what is not an InputError: " + error);
    }
  }
  int badAbsorbed() const { return bad_absorbed_; }
  int badRefused() const { return bad_refused_; }
  const Tally& badInputTally() const { return bad_input_; }
  /// Blocks whose value was not finite after a window (the first few).
  const std::vector<std::string>& nonFiniteStates() const { return non_finite_states_; }

  void initialized(const SensorContext& context) {
    if (states_ == nullptr) states_ = dynamic_cast<kernel::StateRegistryImpl*>(context.states);
    if (graph_ == nullptr) graph_ = dynamic_cast<kernel::GraphManager*>(context.graph);
  }

  void setTolerance(double tolerance) { tolerance_ = tolerance; }

  /// A sensor re-anchored `block` in the onMarginalize() call whose factors are checked next:
  /// the kernel moves the anchor once the call returns, the factors are expressed in the new one.
  void reanchored(const std::string& block, KeyframeId anchor) { reanchored_[block] = anchor; }
  void forgetReanchored() { reanchored_.clear(); }

  void consumed(Timestamp stamp) { stream_time_ = std::max(stream_time_, stamp); }

  void readyUntil(const std::string& sensor, Timestamp ready) {
    if (!tested(sensor)) return;
    digest_.push_back("ready " + sensor + " " + std::to_string(ready));
    const Timestamp effective = std::min(ready, stream_time_);
    auto [it, first] = last_ready_.emplace(sensor, effective);
    if (!first && effective < it->second) {
      ready_.fail(sensor + ": readyUntil() went back from " + seconds(it->second) + " to " +
                  seconds(effective) + " (stream time " + seconds(stream_time_) + ")");
    } else {
      ready_.pass();
    }
    it->second = std::max(it->second, effective);
  }

  void keyframe(const KeyframeInfo& info) {
    if (first_keyframe_ || states_ == nullptr) return;
    const double* pose = states_->find(state_names::navPose(info.id));
    if (pose != nullptr) first_keyframe_ = std::make_pair(info.stamp, Pose::fromArray(pose));
  }

  void error(const std::string& sensor, const std::string& call, const std::string& message) {
    errors_.push_back(sensor + " " + call + ": " + message);
  }

  void reported(const std::string& sensor, const std::vector<ReportValue>& values) {
    if (tested(sensor)) {
      for (const ReportValue& v : values) {
        Hash h;
        h.add(v.values.data(), v.values.size() * sizeof(double));
        digest_.push_back("report " + sensor + " " + v.key + " " + hex(h.value));
      }
    }
    noteGoneBlocks();
    if (tested(sensor)) checkActiveFactors(sensor);
    checkStatesFinite();
  }

  // Before the kernel sees a factor of a sensor under test: is it on a block that has left?
  void beforeAdd(const std::string& sensor, const Factor& factor) {
    if (states_ == nullptr) return;
    noteGoneBlocks();
    for (const std::string& name : factor.blocks()) {
      const BlockInfo* info = states_->info(name);
      const auto gone = gone_.find(name);
      if (info != nullptr && info->status == BlockStatus::kMarginalized) {
        marginalised_.fail("window " + std::to_string(window()) + ": " + sensor +
                           " handed over a factor (modality '" + std::string(1, factor.modality()) +
                           "', keyframe " + std::to_string(factor.keyframe()) + ") on '" + name +
                           "', which is being marginalised");
        return;
      }
      if (info == nullptr && gone != gone_.end()) {
        marginalised_.fail("window " + std::to_string(window()) + ": " + sensor +
                           " handed over a factor (modality '" + std::string(1, factor.modality()) +
                           "', keyframe " + std::to_string(factor.keyframe()) + ") on '" + name +
                           "', which left the window (marginalised) in window " +
                           std::to_string(gone->second));
        return;
      }
    }
    marginalised_.pass();
  }

  // The factor checks of what a sensor handed over in one call.
  void checkHandedOver(
      const std::string& sensor,
      const std::vector<std::pair<FactorId, std::shared_ptr<const Factor>>>& added) {
    if (!tested(sensor) || states_ == nullptr) return;
    for (const auto& [id, factor] : added) {
      ++emitted_[sensor];
      ++by_modality_[factor->modality()];
      checkOne(sensor, id, *factor);
    }
  }

  // --- results ---
  std::size_t windows() const { return graph_ != nullptr ? graph_->windowsSolved() : windows_; }
  std::int64_t keyframes() const {
    return graph_ != nullptr ? graph_->keyframesCreated() : keyframes_;
  }
  /// The run is over and its kernel about to go: keeps the counts, forgets the kernel's objects
  /// (the results above stay readable after runFixture() returns).
  void detach() {
    if (graph_ != nullptr) {
      windows_ = graph_->windowsSolved();
      keyframes_ = graph_->keyframesCreated();
    }
    forgetKernel();
  }
  void forgetKernel() {
    graph_ = nullptr;
    states_ = nullptr;
  }
  const std::map<std::string, int>& emitted() const { return emitted_; }
  const std::map<char, int>& byModality() const { return by_modality_; }
  const std::map<std::string, Tally>& factorTallies() const { return factor_tallies_; }
  const Tally& ready() const { return ready_; }
  const Tally& marginalised() const { return marginalised_; }
  const std::vector<std::string>& errors() const { return errors_; }
  const std::vector<std::string>& digest() const { return digest_; }
  const std::string& noZeroResidual() const {
    return truth_ ? truth_->no_zero_residual : no_truth_;
  }
  double tolerance() const { return tolerance_; }
  /// The largest |e_i| of the factors judged at the truth.
  double largestAtTruth() const { return largest_at_truth_; }

 private:
  std::int64_t window() const { return graph_ != nullptr ? graph_->windowsSolved() : 0; }

  // Blocks that existed and are gone (marginalised, or removed) since the last look.
  void noteGoneBlocks() {
    if (states_ == nullptr) return;
    std::set<std::string> now;
    for (const BlockInfo* info : states_->blocks()) now.insert(info->name);
    for (const std::string& name : known_) {
      if (!now.count(name)) gone_.emplace(name, window());
    }
    known_ = std::move(now);
  }

  // After a window: every block's value is finite (a NaN measurement that reached a state would
  // end up in the trajectory).
  void checkStatesFinite() {
    if (states_ == nullptr || non_finite_states_.size() >= kMaxDetails) return;
    for (const BlockInfo* info : states_->blocks()) {
      const double* value = states_->find(info->name);
      if (value == nullptr) continue;
      for (int i = 0; i < info->ambient_size; ++i) {
        if (std::isfinite(value[i])) continue;
        const std::string line = "after window " + std::to_string(window()) + ": '" +
                                 info->name + "' is not finite";
        if (std::find(seen_non_finite_.begin(), seen_non_finite_.end(), info->name) ==
            seen_non_finite_.end()) {
          seen_non_finite_.push_back(info->name);
          non_finite_states_.push_back(line);
        }
        break;
      }
    }
  }

  // After a window: no active factor of `sensor` stays on a block that left.
  void checkActiveFactors(const std::string& sensor) {
    if (graph_ == nullptr) return;
    for (const auto& [id, entry] : graph_->factors().active()) {
      if (entry.owner != sensor) continue;
      for (const std::string& name : entry.factor->blocks()) {
        const BlockInfo* info = states_->info(name);
        if (info == nullptr || info->status == BlockStatus::kMarginalized) {
          marginalised_.fail("after window " + std::to_string(window()) + ": " + sensor +
                             "'s factor #" + std::to_string(id) + " is still active on '" + name +
                             "', which left the window");
          break;
        }
      }
    }
  }

  // The source's truth, read when first needed (the source is open by the first emit()).
  const SourceTruth* truth() {
    if (truth_ || !no_truth_.empty()) return truth_ ? &*truth_ : nullptr;
    SourceTruth t;
    try {
      if (!source_ || !source_->hasGroundTruth()) {
        no_truth_ = "the source has no ground truth";
        return nullptr;
      }
      t.trajectory = TruthTrajectory(source_->groundTruth());
      std::error_code ec;
      fs::create_directories(extras_dir_, ec);
      source_->writeExtras(extras_dir_.string());
    } catch (const std::exception& e) {
      no_truth_ = std::string("the source's truth could not be read: ") + e.what();
      return nullptr;
    }
    const fs::path file = extras_dir_ / "truth.yaml";
    YAML::Node root;
    try {
      if (fs::exists(file)) root = YAML::LoadFile(file.string());
    } catch (const std::exception& e) {
      t.no_zero_residual = "the source's truth.yaml cannot be read: " + std::string(e.what());
    }
    if (t.no_zero_residual.empty() && !root) {
      t.no_zero_residual =
          "the source writes no truth.yaml (its calibration truth and whether "
          "the data is noise-free)";
    }
    if (root) {
      t.sensors = child(root, "sensors");
      const YAML::Node origin = child(root, "origin");
      if (origin && origin.IsMap()) {
        try {
          t.origin = GeodeticPoint{child(origin, "lat_deg").as<double>(),
                                   child(origin, "lon_deg").as<double>(),
                                   child(origin, "h_m").as<double>()};
        } catch (const YAML::Exception&) {
        }
      }
      bool noise = true;
      try {
        const YAML::Node n = child(root, "noise");
        noise = !n || n.as<bool>();
      } catch (const YAML::Exception&) {
      }
      if (noise) {
        t.no_zero_residual =
            "the fixture's data is not noise-free (truth.yaml: noise is not "
            "false; set source.noise: false)";
      }
      if (t.no_zero_residual.empty() && t.sensors && t.sensors.IsMap()) {
        for (YAML::const_iterator it = t.sensors.begin(); it != t.sensors.end(); ++it) {
          double dt = 0.0;
          try {
            const YAML::Node d = child(it->second, "dt_s");
            if (d) dt = d.as<double>();
          } catch (const YAML::Exception&) {
          }
          if (dt != 0.0) {
            std::ostringstream text;
            text << "a true time offset is not 0 (" << it->first.Scalar() << " dt_s = " << dt
                 << "): first-order models (eq. 8, 13) are exact only at dt = 0; every other "
                    "check ran";
            t.no_zero_residual = text.str();
            break;
          }
        }
      }
    }
    truth_ = std::move(t);
    return &*truth_;
  }

  // T_w_truth: the ground truth's frame in the estimator's world frame now. ENU world: the
  // exact transform between the two ENU origins. Gravity-aligned world (before a GNSS
  // alignment): the yaw and translation that put the truth at the first keyframe onto the
  // first keyframe's initial state (the IMU's initialisation defines the frame: its roll and
  // pitch come from gravity, exact on noise-free data).
  std::optional<Pose> worldFromTruth(const SourceTruth& truth, std::string& why) {
    const WorldFrame world = graph_->worldFrame();
    if (world.enu) {
      if (!truth.origin) {
        why = "the world frame is ENU, and truth.yaml has no origin";
        return std::nullopt;
      }
      return enuToEnu(world.origin, *truth.origin);
    }
    if (!first_keyframe_) {
      why = "the first keyframe's initial state was not seen";
      return std::nullopt;
    }
    const std::optional<NavTruth> at0 = truth.trajectory.at(first_keyframe_->first);
    if (!at0) {
      why = "no ground truth at the first keyframe (" + seconds(first_keyframe_->first) + ")";
      return std::nullopt;
    }
    const Eigen::Matrix3d dR =
        first_keyframe_->second.q.toRotationMatrix() * at0->T_w_b.q.toRotationMatrix().transpose();
    const double yaw = std::atan2(dR(1, 0), dR(0, 0));
    const Eigen::Quaterniond q(so3::rotZ(yaw));
    return Pose(first_keyframe_->second.p - q * at0->T_w_b.p, q.normalized());
  }

  // The true values of one block, or nothing (with why).
  std::optional<std::vector<double>> truthOf(const std::string& name, const SourceTruth& truth,
                                             const std::optional<Pose>& T_w_truth,
                                             const std::string& no_world, std::string& why) {
    const BlockInfo* info = states_->info(name);
    if (info == nullptr) {
      why = "block '" + name + "' is not in the registry";
      return std::nullopt;
    }
    auto parts = [&name]() {
      std::vector<std::string> out;
      std::size_t begin = 0;
      while (true) {
        const std::size_t end = name.find('/', begin);
        out.push_back(
            name.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
        if (end == std::string::npos) return out;
        begin = end + 1;
      }
    }();
    if (parts.size() == 3 && parts[0] == "nav" &&
        (parts[2] == "pose" || parts[2] == "speed_bias")) {
      KeyframeId kf = kNoKeyframe;
      try {
        kf = std::stoll(parts[1]);
      } catch (const std::exception&) {
      }
      const std::optional<KeyframeInfo> keyframe = graph_->keyframe(kf);
      if (!keyframe) {
        why = "'" + name + "' is not a block of a keyframe in the window";
        return std::nullopt;
      }
      if (!T_w_truth) {
        why = no_world;
        return std::nullopt;
      }
      const std::optional<NavTruth> nav = truth.trajectory.at(keyframe->stamp);
      if (!nav) {
        why = "no ground truth at keyframe " + parts[1] + " (" + seconds(keyframe->stamp) + ")";
        return std::nullopt;
      }
      if (parts[2] == "pose") {
        std::vector<double> x(state_names::kPoseSize);
        (*T_w_truth * nav->T_w_b).toArray(x.data());
        return x;
      }
      // Velocity in the world frame; the biases of noise-free data are 0.
      std::vector<double> x(state_names::kSpeedBiasSize, 0.0);
      const Eigen::Vector3d v = T_w_truth->q * nav->v_w;
      for (int i = 0; i < 3; ++i) x[i] = v[i];
      return x;
    }
    if (parts.size() >= 3 && parts[0] == "calib") {
      const YAML::Node sensor = child(truth.sensors, parts[1]);
      if (!sensor || !sensor.IsMap()) {
        why = "truth.yaml has no truth of sensor '" + parts[1] + "' (block '" + name + "')";
        return std::nullopt;
      }
      if (parts.size() == 3 && parts[2] == "extrinsic") {
        for (YAML::const_iterator it = sensor.begin(); it != sensor.end(); ++it) {
          if (it->first.Scalar().rfind("T_b_", 0) != 0) continue;
          const auto p = numbers(child(it->second, "p"), 3);
          const auto q = numbers(child(it->second, "q"), 4);
          if (!p || !q) break;
          std::vector<double> x = *p;
          x.insert(x.end(), q->begin(), q->end());
          return x;
        }
      } else if ((parts.size() == 3 || parts.size() == 4) && parts[2] == "dt") {
        if (const auto dt = [&]() -> std::optional<double> {
              try {
                const YAML::Node d = child(sensor, "dt_s");
                return d ? std::optional<double>(d.as<double>()) : std::nullopt;
              } catch (const YAML::Exception&) {
                return std::nullopt;
              }
            }()) {
          return std::vector<double>{*dt};
        }
      } else if (parts.size() == 3 && parts[2] == "lever_arm") {
        if (const auto l = numbers(child(sensor, "lever_arm"), 3)) return *l;
      }
      why = "truth.yaml has no value for block '" + name + "'";
      return std::nullopt;
    }
    if (parts.size() == 3 && parts[0] == "feat") return featureTruth(parts, *info, truth, T_w_truth, no_world, why);
    why = "the kit knows no truth of block '" + name + "'";
    return std::nullopt;
  }

  // A feature's inverse depth feat/<cam>/<track id> (vilog/state_names.h: λ = 1/Z of the point
  // in the camera frame of its anchor keyframe): the landmark its track follows
  // (<cam>_tracks.csv beside truth.yaml: track_id,landmark_id,x_m,y_m,z_m in the ground truth's
  // frame), seen from the true pose at the anchor keyframe through the true T_b_c.
  std::optional<std::vector<double>> featureTruth(const std::vector<std::string>& parts,
                                                  const BlockInfo& info, const SourceTruth& truth,
                                                  const std::optional<Pose>& T_w_truth,
                                                  const std::string& no_world, std::string& why) {
    const std::string& camera = parts[1];
    const std::map<std::uint64_t, Eigen::Vector3d>& landmarks = tracksOf(camera);
    std::uint64_t id = 0;
    try {
      id = std::stoull(parts[2]);
    } catch (const std::exception&) {
      why = "feature block '" + info.name + "' has no track id";
      return std::nullopt;
    }
    const auto landmark = landmarks.find(id);
    if (landmark == landmarks.end()) {
      why = "no landmark of track " + parts[2] + " in " + camera + "_tracks.csv";
      return std::nullopt;
    }
    const auto moved = reanchored_.find(info.name);
    const KeyframeId anchor_id = moved != reanchored_.end() ? moved->second : info.anchor;
    const std::optional<KeyframeInfo> anchor = graph_->keyframe(anchor_id);
    if (!anchor) {
      why = "the anchor of '" + info.name + "' is not a keyframe of the window";
      return std::nullopt;
    }
    // λ does not depend on the world frame: the truth's own frame serves.
    (void)T_w_truth;
    (void)no_world;
    const std::optional<NavTruth> nav = truth.trajectory.at(anchor->stamp);
    if (!nav) {
      why = "no ground truth at keyframe " + std::to_string(anchor_id);
      return std::nullopt;
    }
    const YAML::Node T = child(child(truth.sensors, camera), "T_b_c");
    const auto p = numbers(child(T, "p"), 3);
    const auto q = numbers(child(T, "q"), 4);
    if (!p || !q) {
      why = "truth.yaml has no T_b_c of camera '" + camera + "'";
      return std::nullopt;
    }
    const Pose T_b_c(Eigen::Vector3d((*p)[0], (*p)[1], (*p)[2]),
                     Eigen::Quaterniond((*q)[3], (*q)[0], (*q)[1], (*q)[2]).normalized());
    const Eigen::Vector3d p_c = (nav->T_w_b * T_b_c).inverse() * landmark->second;
    if (!(p_c.z() > 0.0)) {
      why = "the landmark of '" + info.name + "' is behind its anchor camera";
      return std::nullopt;
    }
    return std::vector<double>{1.0 / p_c.z()};
  }

  // The landmarks of a camera's tracks, read once from <cam>_tracks.csv (empty when absent).
  const std::map<std::uint64_t, Eigen::Vector3d>& tracksOf(const std::string& camera) {
    auto [it, fresh] = tracks_.try_emplace(camera);
    if (!fresh) return it->second;
    std::ifstream in(extras_dir_ / (camera + "_tracks.csv"));
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#' || line[0] == 't') continue;
      std::istringstream row(line);
      std::string field;
      std::vector<std::string> f;
      while (std::getline(row, field, ',')) f.push_back(field);
      if (f.size() != 5) continue;
      try {
        it->second[std::stoull(f[0])] = Eigen::Vector3d(std::stod(f[2]), std::stod(f[3]), std::stod(f[4]));
      } catch (const std::exception&) {
      }
    }
    return it->second;
  }

  std::string describe(const std::string& sensor, FactorId id, const Factor& factor) const {
    std::string text = sensor + " factor #" + std::to_string(id) + " (modality '" +
                       std::string(1, factor.modality()) + "', keyframe " +
                       std::to_string(factor.keyframe());
    if (graph_ != nullptr) {
      if (const auto kf = graph_->keyframe(factor.keyframe())) text += " at " + seconds(kf->stamp);
    }
    text += ", window " + std::to_string(window()) + ", " + std::to_string(factor.residualDim()) +
            "-dim on";
    for (std::size_t i = 0; i < factor.blocks().size(); ++i) {
      text += (i == 0 ? " " : ", ") + factor.blocks()[i];
    }
    return text + ")";
  }

  // The digest of one evaluation at the registry's values: residual and every Jacobian (and the
  // largest |e_i| into `largest`, when given).
  std::string evaluation(const Factor& factor, double* largest = nullptr) const {
    try {
      const std::vector<double*> parameters = kernel::gatherParameterBlocks(factor, *states_);
      const int dim = factor.residualDim();
      if (dim < 1 || dim > 100000) return "no-dim";
      std::vector<double> e(static_cast<std::size_t>(dim), 0.0);
      std::vector<std::vector<double>> J;
      std::vector<double*> jp;
      for (const std::string& name : factor.blocks()) {
        J.emplace_back(static_cast<std::size_t>(dim * states_->info(name)->ambient_size), 0.0);
      }
      for (auto& j : J) jp.push_back(j.data());
      const bool ok = factor.evaluate(parameters.data(), e.data(), jp.data());
      if (largest != nullptr && ok) {
        for (double v : e)
          *largest = std::max(*largest, std::isfinite(v) ? std::fabs(v) : HUGE_VAL);
      }
      Hash h;
      h.add(e.data(), e.size() * sizeof(double));
      for (const auto& j : J) h.add(j.data(), j.size() * sizeof(double));
      return (ok ? "ok " : "false ") + hex(h.value);
    } catch (const std::exception& ex) {
      return std::string("threw ") + ex.what();
    }
  }

  void checkOne(const std::string& sensor, FactorId id, const Factor& factor) {
    const std::string what = describe(sensor, id, factor);
    std::string line = "factor " + sensor + " " + std::to_string(id) + " " +
                       std::string(1, factor.modality()) + " " + std::to_string(factor.keyframe()) +
                       " " + std::to_string(factor.residualDim());
    for (const std::string& b : factor.blocks()) line += " " + b;
    line += " estimate " + evaluation(factor);

    // The truth of every block, when the data allows the residual at the truth to be judged.
    const SourceTruth* t = truth();
    std::string no_zero = t == nullptr ? no_truth_ : t->no_zero_residual;
    std::vector<std::pair<double*, std::vector<double>>> saved;
    bool all_blocks_known = true;
    if (t != nullptr) {
      std::string no_world;
      const std::optional<Pose> T_w_truth = worldFromTruth(*t, no_world);
      std::vector<std::pair<double*, std::vector<double>>> truth_values;
      for (const std::string& name : factor.blocks()) {
        std::string why;
        const auto value = truthOf(name, *t, T_w_truth, no_world, why);
        double* x = states_->find(name);
        const BlockInfo* info = states_->info(name);
        if (!value || x == nullptr || info == nullptr ||
            static_cast<int>(value->size()) != info->ambient_size) {
          if (why.empty()) why = "no usable truth of block '" + name + "'";
          if (no_zero.empty()) no_zero = why;
          all_blocks_known = false;
          break;
        }
        truth_values.emplace_back(x, *value);
      }
      if (all_blocks_known) {
        for (auto& [x, value] : truth_values) {
          const int size = static_cast<int>(value.size());
          saved.emplace_back(x, std::vector<double>(x, x + size));
          std::copy(value.begin(), value.end(), x);
        }
      }
    }
    const bool at_truth = !saved.empty();

    FactorCheckOptions options = factor_options_;
    options.name_prefix = "factor";
    options.expect_zero_residual = at_truth && no_zero.empty();
    options.zero_residual_tolerance = tolerance_;
    const Report report = checkFactor(factor, *states_, options);
    if (at_truth) {
      double largest = 0.0;
      line += " truth " + evaluation(factor, &largest);
      if (options.expect_zero_residual) largest_at_truth_ = std::max(largest_at_truth_, largest);
    }
    for (auto& [x, value] : saved) std::copy(value.begin(), value.end(), x);
    digest_.push_back(line);

    for (const CheckResult& r : report.results()) {
      const std::string name = r.name.substr(r.name.find('.') + 1);
      Tally& tally = factor_tallies_[name];
      switch (r.outcome) {
        case Outcome::kPass:
          tally.pass();
          break;
        case Outcome::kFail:
          tally.fail(what + ": " + r.message, r.details);
          break;
        case Outcome::kSkip:
          tally.skip(name == "zero_residual" && !no_zero.empty() ? no_zero : r.message);
          break;
      }
    }
  }

  std::set<std::string> tested_;
  FactorCheckOptions factor_options_;
  std::shared_ptr<SourcePlugin> source_;
  fs::path extras_dir_;
  kernel::StateRegistryImpl* states_ = nullptr;
  kernel::GraphManager* graph_ = nullptr;
  double tolerance_ = 1e-3;
  double largest_at_truth_ = 0.0;
  Timestamp stream_time_ = std::numeric_limits<Timestamp>::min();
  std::map<std::string, Timestamp> last_ready_;
  std::optional<std::pair<Timestamp, Pose>> first_keyframe_;
  std::optional<SourceTruth> truth_;
  std::map<std::string, std::map<std::uint64_t, Eigen::Vector3d>> tracks_;
  std::map<std::string, KeyframeId> reanchored_;
  std::string no_truth_;
  std::set<std::string> known_;
  std::map<std::string, std::int64_t> gone_;
  std::map<std::string, int> emitted_;
  std::map<char, int> by_modality_;
  std::map<std::string, Tally> factor_tallies_;
  Tally ready_;
  Tally marginalised_;
  std::vector<std::string> errors_;
  std::vector<std::string> digest_;
  std::optional<InputFault> fault_;
  std::size_t windows_ = 0;
  std::int64_t keyframes_ = 0;
  Tally bad_input_;
  int bad_absorbed_ = 0;
  int bad_refused_ = 0;
  std::vector<std::string> non_finite_states_;
  std::vector<std::string> seen_non_finite_;
};

void RecordingMarginalization::reanchor(const std::string& block, KeyframeId new_anchor) {
  inner_.reanchor(block, new_anchor);
  run_.reanchored(block, new_anchor);
}

FactorId RecordingBatch::add(std::shared_ptr<const Factor> factor) {
  if (tested_ && factor) run_.beforeAdd(sensor_, *factor);
  const FactorId id = inner_.add(factor);
  if (factor) added_.emplace_back(id, std::move(factor));
  return id;
}

// The proxy in front of every sensor of the fixture: forwards each call to the plugin and tells
// the run what crossed. Exceptions pass through unchanged (after being noted), so the kernel
// handles them as in production.
class RecordingSensor final : public SensorPlugin {
 public:
  RecordingSensor(std::string name, std::shared_ptr<SensorPlugin> inner, FixtureRun& run)
      : name_(std::move(name)), inner_(std::move(inner)), run_(run) {}

  ParamSchema parameters() const override { return inner_->parameters(); }
  std::string exampleParameters() const override { return inner_->exampleParameters(); }
  void configure(const YAML::Node& params, const PluginContext& context) override {
    inner_->configure(params, context);
  }
  Modality modality() const override { return inner_->modality(); }
  double truthResidualTolerance() const override { return inner_->truthResidualTolerance(); }
  Timestamp expectedGap() const override {
    return noted("expectedGap()", [&] { return inner_->expectedGap(); });
  }

  void initialize(const SensorContext& context) override {
    run_.initialized(context);
    noted("initialize()", [&] { inner_->initialize(context); });
  }
  void consume(const MeasurementData& measurement) override {
    run_.consumed(stampOf(measurement));
    const bool inject = injectHere();
    const InputFault fault = run_.fault() ? *run_.fault() : InputFault::kNan;
    if (inject && fault != InputFault::kOutOfOrder) {
      if (const std::optional<MeasurementData> bad = badCopy(fault, measurement)) deliverBad(*bad);
    }
    noted("consume()", [&] { inner_->consume(measurement); });
    run_.readyUntil(name_, noted("readyUntil()", [&] { return inner_->readyUntil(); }));
    if (run_.fault() && run_.tested(name_)) {
      if (inject && fault == InputFault::kOutOfOrder && previous_ &&
          stampOf(*previous_) < stampOf(measurement)) {
        deliverBad(*previous_);
      }
      previous_ = measurement;
    }
  }
  Timestamp readyUntil() const override {
    const Timestamp ready = noted("readyUntil()", [&] { return inner_->readyUntil(); });
    run_.readyUntil(name_, ready);
    return ready;
  }
  void onWorldTransform(const Pose& T_new_old) override {
    noted("onWorldTransform()", [&] { inner_->onWorldTransform(T_new_old); });
  }
  void onKeyframe(const KeyframeInfo& keyframe) override {
    run_.keyframe(keyframe);
    noted("onKeyframe()", [&] { inner_->onKeyframe(keyframe); });
  }
  void emit(WindowBatch& batch) override {
    RecordingBatch recording(batch, run_, name_, run_.tested(name_));
    try {
      noted("emit()", [&] { inner_->emit(recording); });
    } catch (...) {
      run_.checkHandedOver(name_, recording.added());
      throw;
    }
    run_.checkHandedOver(name_, recording.added());
  }
  void onMarginalize(MarginalizationBatch& batch) override {
    RecordingMarginalization recording(batch, run_, name_, run_.tested(name_));
    try {
      noted("onMarginalize()", [&] { inner_->onMarginalize(recording); });
    } catch (...) {
      run_.checkHandedOver(name_, recording.recorded().added());
      run_.forgetReanchored();
      throw;
    }
    run_.checkHandedOver(name_, recording.recorded().added());
    run_.forgetReanchored();
  }
  std::vector<ReportValue> report() const override {
    std::vector<ReportValue> values = noted("report()", [&] { return inner_->report(); });
    run_.reported(name_, values);
    return values;
  }

 private:
  // Bad input goes to a sensor under test now and then: before (or after) its 3rd measurement,
  // then at gaps of at least 5 growing by 30 %, so that it keeps running on good data in between
  // and a 200 Hz IMU meets bad samples over the whole fixture, not only in its first second.
  bool injectHere() {
    if (!run_.fault() || !run_.tested(name_)) return false;
    if (++consumed_ != next_injection_) return false;
    next_injection_ = std::max(next_injection_ + 5, next_injection_ * 13 / 10);
    return true;
  }

  // Hands a bad copy over, as the kernel would, and tells the run how the plugin took it.
  void deliverBad(const MeasurementData& bad) {
    const Timestamp stamp = stampOf(bad);
    try {
      inner_->consume(bad);
      run_.badInput(name_, stamp, "", true);
    } catch (const InputError& e) {
      run_.badInput(name_, stamp, e.what(), true);
    } catch (const std::exception& e) {
      run_.badInput(name_, stamp, e.what(), false);
    } catch (...) {
      run_.badInput(name_, stamp, "an exception that is not a std::exception", false);
    }
    run_.readyUntil(name_, noted("readyUntil()", [&] { return inner_->readyUntil(); }));
  }

  template <class F>
  auto noted(const char* call, F&& f) const -> decltype(f()) {
    try {
      return f();
    } catch (const std::exception& e) {
      run_.error(name_, call, e.what());
      throw;
    } catch (...) {
      run_.error(name_, call, "an exception that is not a std::exception");
      throw;
    }
  }

  std::string name_;
  std::shared_ptr<SensorPlugin> inner_;
  FixtureRun& run_;
  long consumed_ = 0;
  long next_injection_ = 3;
  std::optional<MeasurementData> previous_;
};

// A fresh scratch folder for one fixture run's outputs and the source's extras.
fs::path scratchFolder() {
  static int counter = 0;
  const fs::path dir =
      fs::temp_directory_path() /
      ("vilog_check_sensor_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  return dir;
}

// YAML's double-quoted form of a path, for a --set value.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// What one run of the fixture gave.
struct RunResult {
  std::unique_ptr<FixtureRun> run;
  std::string failure;  // the run could not be made or did not reach its end
  std::vector<std::string> tested;
};

RunResult runFixture(const SensorCheckOptions& options, const FactorCheckOptions& factor_options,
                     std::optional<InputFault> fault = std::nullopt) {
  RunResult result;
  // The plugin search path: the library's folder first, then the fixture's own plugin_paths
  // (resolved against the fixture's folder), as one --set override after the user's.
  std::vector<std::string> overrides = options.overrides;
  {
    const kernel::ConfigDocument document =
        kernel::loadConfig(options.fixture_file.string(), options.overrides);
    std::string paths = "plugin_paths=[";
    bool first = true;
    auto append = [&](const fs::path& dir) {
      paths += (first ? "" : ", ") + quoted(dir.string());
      first = false;
    };
    for (const fs::path& dir : options.first_dirs) append(fs::absolute(dir));
    const YAML::Node own = child(document.root, "plugin_paths");
    if (own && own.IsSequence()) {
      for (const YAML::Node& item : own) {
        if (!item.IsScalar()) continue;
        const fs::path dir(item.Scalar());
        append(dir.is_absolute() ? dir : fs::path(document.configDir()) / dir);
      }
    }
    for (const fs::path& dir : options.last_dirs) append(fs::absolute(dir));
    overrides.push_back(paths + "]");
  }
  const fs::path scratch = scratchFolder();
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup{scratch};

  // ConfigError (a bad fixture) propagates: it is the caller's input.
  kernel::RunAssembly assembly =
      kernel::assembleRun(options.fixture_file.string(), overrides, (scratch / "run").string(),
                          kernel::AssemblyScope::kEverything);
  std::set<std::string> tested;
  for (const kernel::SensorInstance& sensor : assembly.sensors) {
    if (sensor.node.plugin == options.plugin_name) {
      tested.insert(sensor.node.instance);
      result.tested.push_back(sensor.node.instance);
    }
  }
  if (tested.empty()) {
    result.failure = "the fixture names no sensor of plugin '" + options.plugin_name +
                     "' (sensors.<name>.plugin)";
    return result;
  }
  if (const kernel::PluginInfo* info = assembly.host->find(options.plugin_name)) {
    std::error_code ec;
    if (!fs::equivalent(info->file, options.library_file, ec)) {
      result.failure = "the fixture's plugin '" + options.plugin_name + "' is loaded from " +
                       info->file.string() + ", not from the library under test";
      return result;
    }
  }

  result.run = std::make_unique<FixtureRun>(tested, factor_options, assembly.source,
                                            scratch / "extras", fault);
  FixtureRun& run = *result.run;
  for (kernel::SensorInstance& sensor : assembly.sensors) {
    if (tested.count(sensor.node.instance)) {
      run.setTolerance(sensor.plugin->truthResidualTolerance());
    }
    sensor.plugin = std::make_shared<RecordingSensor>(sensor.node.instance, sensor.plugin, run);
  }
  // The run's own log lines would drown the report: warnings and below are dropped (`vilog -v`
  // keeps them).
  const spdlog::level::level_enum level = spdlog::default_logger()->level();
  if (level > spdlog::level::debug) spdlog::set_level(spdlog::level::err);
  try {
    kernel::EstimatorRunOptions run_options;
    run_options.progress = false;
    kernel::EstimatorRun estimator(assembly, run_options);
    struct Detach {  // before the estimator (and with it the graph manager) goes
      FixtureRun& run;
      ~Detach() { run.detach(); }
    } detach{run};
    estimator.execute();
  } catch (const std::exception& e) {
    result.failure = std::string("the fixture run stopped: ") + e.what();
  }
  run.forgetKernel();  // when the estimator could not even be made
  spdlog::set_level(level);
  return result;
}

std::string countsText(const std::map<char, int>& by_modality) {
  std::string text;
  for (const auto& [m, n] : by_modality) {
    text += (text.empty() ? "" : ", ") + std::to_string(n) + " " + std::string(1, m);
  }
  return text;
}

void reportTally(Report& report, const std::string& name, const Tally& tally,
                 const std::string& what_passed) {
  if (tally.failed > 0) {
    std::vector<std::string> details = tally.failures;
    if (tally.failed > static_cast<int>(tally.failures.size())) {
      details.push_back("... and " +
                        std::to_string(tally.failed - static_cast<int>(tally.failures.size())) +
                        " more");
    }
    for (const std::string& d : tally.first_failure_details) {
      if (details.size() >= 2 * kMaxDetails + 1) break;
      details.push_back("  " + d);
    }
    report.fail(name,
                std::to_string(tally.failed) + " of " +
                    std::to_string(tally.failed + tally.passed + tally.skipped) +
                    " fail; first: " + tally.failures.front(),
                details);
  } else if (tally.passed == 0 && tally.skipped > 0) {
    report.skip(name, tally.skip_reason);
  } else if (tally.passed == 0) {
    report.skip(name, "nothing to check");
  } else {
    std::string message = std::to_string(tally.passed) + " " + what_passed;
    if (tally.skipped > 0) {
      message += "; " + std::to_string(tally.skipped) + " skipped: " + tally.skip_reason;
    }
    report.pass(name, message);
  }
}

// The second run: the same input, bit for bit the same output.
void checkDeterministic(const SensorCheckOptions& options, const FactorCheckOptions& factor_options,
                        const FixtureRun& run, Report& report) {
  RunResult second = runFixture(options, factor_options);
  if (!second.run || !second.failure.empty()) {
    report.fail("sensor.deterministic",
                "the second run did not reach its end: " +
                    (second.failure.empty() ? std::string("?") : second.failure));
    return;
  }
  const std::vector<std::string>& a = run.digest();
  const std::vector<std::string>& b = second.run->digest();
  const std::size_t common = std::min(a.size(), b.size());
  std::size_t i = 0;
  while (i < common && a[i] == b[i]) ++i;
  if (i == common && a.size() == b.size()) {
    report.pass("sensor.deterministic",
                "two runs bit-identical: " + std::to_string(a.size()) +
                    " records (factors with their residuals and Jacobians at the estimate and at "
                    "the truth, readyUntil(), report())");
  } else {
    report.fail("sensor.deterministic",
                "the two runs differ at record " + std::to_string(i + 1) + " of " +
                    std::to_string(a.size()),
                {"first run:  " + (i < a.size() ? a[i] : std::string("(ended)")),
                 "second run: " + (i < b.size() ? b[i] : std::string("(ended)"))});
  }
}

// One run with bad input of one kind handed to the sensors under test: each bad copy dropped or
// refused with an InputError, the run reaching its end, every factor finite, every state finite.
void checkBadInput(const SensorCheckOptions& options, const FactorCheckOptions& factor_options,
                   InputFault fault, Report& report) {
  const std::string name = std::string("sensor.bad_input.") + inputFaultName(fault);
  RunResult result = runFixture(options, factor_options, fault);
  if (!result.run) {
    report.fail(name, "the run could not be made: " + result.failure);
    return;
  }
  const FixtureRun& run = *result.run;
  const int handed = run.badAbsorbed() + run.badRefused() + run.badInputTally().failed;
  if (handed == 0) {
    report.skip(name, std::string("no measurement of the sensor(s) under test has a ") +
                          (fault == InputFault::kEmpty ? "meaning when empty" : "value to spoil") +
                          " (or too few arrived)");
    return;
  }
  std::vector<std::string> problems;
  if (!result.failure.empty()) problems.push_back(result.failure);
  for (const std::string& f : run.badInputTally().failures) problems.push_back(f);
  for (const std::string& e : run.errors()) problems.push_back("a later call threw: " + e);
  for (const char* check : {"finite", "outputs_written"}) {
    const auto it = run.factorTallies().find(check);
    if (it == run.factorTallies().end()) continue;
    for (const std::string& f : it->second.failures) {
      problems.push_back(std::string("a factor fails '") + check + "': " + f);
    }
  }
  for (const std::string& line : run.nonFiniteStates()) problems.push_back(line);
  if (!problems.empty()) {
    std::vector<std::string> details(
        problems.begin() + 1,
        problems.begin() + std::min<std::ptrdiff_t>(kMaxDetails, problems.size()));
    report.fail(name,
                std::to_string(handed) + " bad measurement(s) handed over; " +
                    std::to_string(problems.size()) + " problem(s); first: " + problems.front(),
                details);
    return;
  }
  report.pass(name, std::to_string(handed) + " bad measurement(s) handed over: " +
                        std::to_string(run.badAbsorbed()) + " dropped or kept without a word, " +
                        std::to_string(run.badRefused()) +
                        " refused with an InputError; the run went on to its end, every factor "
                        "and every state finite");
}

}  // namespace

void checkSensor(const SensorCheckOptions& options, Report& report) {
  FactorCheckOptions factor_options;
  factor_options.jacobian_relative_precision = options.jacobian_relative_precision;
  factor_options.relative_step_size = options.relative_step_size;

  RunResult first = runFixture(options, factor_options);
  auto skipAll = [&report](const std::string& why) {
    report.skip("sensor.runs_clean", why);
    for (const char* check : kFactorChecks)
      report.skip(std::string("sensor.factors.") + check, why);
    report.skip("sensor.ready_until", why);
    report.skip("sensor.marginalised_blocks", why);
    report.skip("sensor.deterministic", why);
    for (InputFault fault : kInputFaults) {
      report.skip(std::string("sensor.bad_input.") + inputFaultName(fault), why);
    }
  };
  if (!first.run) {
    report.fail("sensor.fixture", first.failure);
    skipAll("the fixture did not run");
    return;
  }
  const FixtureRun& run = *first.run;
  std::string sensors_text;
  int emitted = 0;
  for (const std::string& s : first.tested) {
    const auto it = run.emitted().find(s);
    const int n = it == run.emitted().end() ? 0 : it->second;
    emitted += n;
    sensors_text += (sensors_text.empty() ? "" : ", ") + s + " " + std::to_string(n);
  }
  const std::string summary = std::to_string(run.windows()) + " windows, " +
                              std::to_string(run.keyframes()) +
                              " keyframes; factors emitted: " + sensors_text +
                              (emitted > 0 ? " (" + countsText(run.byModality()) + ")" : "");
  if (!first.failure.empty()) {
    report.fail("sensor.fixture", first.failure + " (" + summary + ")");
  } else if (emitted == 0) {
    report.fail("sensor.fixture",
                "the sensor(s) under test emitted no factor on the fixture: " + summary +
                    " (the checks would be vacuous; a longer or "
                    "richer fixture?)");
  } else {
    report.pass("sensor.fixture", summary);
  }

  if (run.errors().empty()) {
    report.pass("sensor.runs_clean", "no call of any sensor threw");
  } else {
    std::vector<std::string> details(
        run.errors().begin(),
        run.errors().begin() + std::min<std::ptrdiff_t>(kMaxDetails, run.errors().size()));
    report.fail(
        "sensor.runs_clean",
        std::to_string(run.errors().size()) + " call(s) threw; first: " + run.errors().front(),
        details);
  }

  for (const char* check : kFactorChecks) {
    const auto it = run.factorTallies().find(check);
    const std::string name = std::string("sensor.factors.") + check;
    if (it == run.factorTallies().end()) {
      report.skip(name, "no factor was checked");
      continue;
    }
    std::string passed = "factor(s) pass";
    if (std::string(check) == "zero_residual") {
      std::ostringstream text;
      text << "factor(s) within " << run.tolerance()
           << " (truthResidualTolerance()) of 0 at the truth: max |e_i| = " << run.largestAtTruth();
      passed = text.str();
    }
    reportTally(report, name, it->second, passed);
  }
  reportTally(report, "sensor.ready_until", run.ready(),
              "readyUntil() observations, none going back");
  reportTally(report, "sensor.marginalised_blocks", run.marginalised(),
              "factors handed over, none on a block that left the window, and none left on one");

  checkDeterministic(options, factor_options, run, report);
  for (InputFault fault : kInputFaults) checkBadInput(options, factor_options, fault, report);
}

}  // namespace vilog::conformance
