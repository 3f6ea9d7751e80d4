// The LiDAR plugin's depth service (plugins/lidar/lidar_depth_provider.h) on simulated `urban`
// sweeps (configs/sim/urban.yaml's suite, seed 1, noise and spurious returns on): five keyframe
// maps made as the plugin makes them (range gate, de-skew to the sweep's start, voxel filter,
// the plugin's default options), de-skewed with the true motion and the true T_b_l so that what
// is measured is the provider, not the estimator. Rays from the camera's place in b_k (the
// suite's true T_b_c) through a grid of its pixels (pinhole, no distortion) are checked against
// the ray-cast truth of the scene (the truth only evaluates): answered rays within 3σ, facing
// walls the LiDAR sees answered, sky and an unknown keyframe not. And the plugin itself: it
// offers the service once, with two LiDARs the first, none when told not to; its provider
// answers nothing for a keyframe it does not hold, nothing for NaN and throws on a non-unit
// direction.
#include "lidar_depth_provider.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "lidar_options.h"
#include "lidar_plugin.h"
#include "sim_source.h"
#include "sweep_deskew.h"
#include "truth_propagation.h"
#include "vilog/service.h"
#include "voxel_filter.h"

namespace vilog::lidar {
namespace {

using sim::SimSource;

// The share of answered rays whose error is within 3σ (the brief's bound), the share of rays
// onto facing walls the LiDAR sees that are answered.
constexpr double kWithinThreeSigma = 0.95;
constexpr double kFacingWallsAnswered = 0.9;
// Sweeps (true start time, s): the vehicle drives after its 30 s static start.
const std::vector<double> kSweepTimes{45.0, 90.0, 135.0, 180.0, 225.0, 270.0};

Pose matrixPose(const YAML::Node& node) {
  const auto rows = node["matrix"].as<std::vector<std::vector<double>>>();
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) T(r, c) = rows[r][c];
  }
  return Pose::fromMatrix(T);
}

// The plugin's options with the suite's own lidar0 node (its guess of T_b_l is not used here).
LidarOptions pluginOptions() {
  return readLidarOptions(YAML::Load("{T_b_l: {p: [0, 0, 0], q: [0, 0, 0, 1]}}"), "sensors.lidar0");
}

struct Keyframe {
  KeyframeId id = 0;
  double t_s = 0.0;  // true time of the sweep's start (= the keyframe's), since the scenario's
  Pose T_w_b;        // truth, for the evaluation only
  PointCloud map_l;
};

class UrbanDepth : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const YAML::Node config = YAML::LoadFile(std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban.yaml");
    YAML::Node params = YAML::Clone(config["source"]);
    params["duration_s"] = kSweepTimes.back() + 2.0;
    const YAML::Node truth = params["truth"];
    T_b_l_ = matrixPose(truth["lidar0"]["T_b_l"]);
    T_b_c_ = matrixPose(truth["cam0"]["T_b_c"]);
    intrinsics_ = YAML::Clone(truth["cam0"]["intrinsics"]);
    const double dt_s = truth["lidar0"]["dt_s"].as<double>();
    const double rate_hz = truth["lidar0"]["rate_hz"].as<double>();
    // Only the chosen sweeps are ray-cast: the others fall in `loss` intervals.
    std::vector<double> starts;
    YAML::Node loss(YAML::NodeType::Sequence);
    double from = 0.0;
    for (double t : kSweepTimes) {
      const double start = std::round((t - dt_s) * rate_hz) / rate_hz + dt_s;
      starts.push_back(start);
      loss.push_back(std::vector<double>{from, start - 0.05});
      from = start + 1.0 / rate_hz + 0.05;
    }
    loss.push_back(std::vector<double>{from, 1e6});
    params["lidar"]["loss"] = loss;

    source_ = new SimSource();
    source_->configure(params, PluginContext{"source", "source", "", nullptr});
    SourceContext context;
    context.sensors.push_back(SensorRequest{"lidar0", "lidar", "", YAML::Node()});
    source_->open(context);
    const Timestamp start_ns = fromSeconds(1700000000.0);
    test::TruthPropagation truth_motion(source_->scenario().trajectory, start_ns);

    const LidarOptions options = pluginOptions();
    Measurement m;
    keyframes_ = new std::map<KeyframeId, Keyframe>();
    KeyframeId id = 100;
    while (source_->next(m)) {
      const auto* sweep = std::get_if<PointCloud>(&m.data);
      if (sweep == nullptr) continue;
      // As the plugin: the range gate, de-skew to the start, the voxel filter.
      PointCloud kept;
      kept.stamp = sweep->stamp;
      for (const LidarPoint& p : sweep->points) {
        const double r = std::sqrt(double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z);
        if (r >= options.min_range_m && r <= options.max_range_m) kept.points.push_back(p);
      }
      const DeskewResult deskewed = deskewSweep(kept, truth_motion, T_b_l_, dt_s);
      ASSERT_EQ(deskewed.status, DeskewStatus::kDone) << deskewed.message;
      VoxelFilterOptions voxel;
      voxel.leaf_m = options.voxel_m;
      voxel.min_range_m = options.min_range_m;
      Keyframe kf;
      kf.id = id++;
      kf.t_s = toSeconds(sweep->stamp - start_ns) + dt_s;
      kf.T_w_b = source_->scenario().trajectory.poseAt(kf.t_s);
      kf.map_l = voxelFilter(deskewed.cloud, voxel);
      (*keyframes_)[kf.id] = std::move(kf);
    }
    ASSERT_EQ(keyframes_->size(), kSweepTimes.size());
    provider_ = new LidarDepthProvider(options.depth, [](KeyframeId k) {
      LidarDepthProvider::KeyframeMap out;
      const auto it = keyframes_->find(k);
      if (it == keyframes_->end()) return out;
      out.map_l = &it->second.map_l;
      out.T_b_l = T_b_l_;
      return out;
    });
    evaluate();
  }
  static void TearDownTestSuite() {
    delete provider_;
    delete keyframes_;
    delete source_;
  }

  // One ray through a pixel of the camera, of one keyframe, with its truth and answer.
  struct RayCase {
    KeyframeId kf = 0;
    Eigen::Vector3d o_b, d_b;
    bool truth_hit = false;
    double truth_depth = 0.0;
    bool facing_wall_seen = false;  // a facade within 30 m, ≤ 60° incidence, in the LiDAR's view
    RayDepthResult answer;
  };

  // The truth of the ray, and whether the LiDAR saw the point it meets (within its beams' fan
  // and with nothing between).
  static RayCase truthOf(const Keyframe& kf, const Eigen::Vector3d& o_b, const Eigen::Vector3d& d_b) {
    RayCase c;
    c.kf = kf.id;
    c.o_b = o_b;
    c.d_b = d_b;
    const Eigen::Vector3d o_w = kf.T_w_b * o_b, d_w = kf.T_w_b.q * d_b;
    sim::RayHit hit;
    c.truth_hit = source_->caster().cast(o_w, d_w, 200.0, hit);
    if (!c.truth_hit) return c;
    c.truth_depth = hit.t;
    const Eigen::Vector3d p_w = o_w + hit.t * d_w;
    const Pose T_w_l = kf.T_w_b * T_b_l_;
    const Eigen::Vector3d p_l = T_w_l.inverse() * p_w;
    const double elevation_deg = std::asin(p_l.z() / p_l.norm()) * 180.0 / M_PI;
    sim::RayHit from_lidar;
    const bool seen = source_->caster().cast(T_w_l.p, (p_w - T_w_l.p).normalized(), 200.0, from_lidar) &&
                      std::abs(from_lidar.t - (p_w - T_w_l.p).norm()) < 0.05;
    c.facing_wall_seen = hit.kind == sim::SurfaceKind::kBuilding && hit.t <= 30.0 &&
                         std::abs(hit.normal.dot(d_w)) >= std::cos(60.0 * M_PI / 180.0) &&
                         std::abs(elevation_deg) <= 14.0 && seen && flatAround(o_w, d_w, hit);
    return c;
  }

  // Whether the surface the ray meets is one plane over the provider's cone there (rays turned
  // by the cone's angle up, down, left and right meet it too): not an edge or a corner.
  static bool flatAround(const Eigen::Vector3d& o_w, const Eigen::Vector3d& d_w, const sim::RayHit& hit) {
    const RayDepthOptions options = pluginOptions().depth;
    const double angle = (options.radius_m + options.radius_per_m * hit.t) / hit.t;
    const Eigen::Vector3d side = d_w.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d up = side.cross(d_w).normalized();
    const Eigen::Vector3d p_w = o_w + hit.t * d_w;
    for (const Eigen::Vector3d& axis : {side, Eigen::Vector3d(-side), up, Eigen::Vector3d(-up)}) {
      const Eigen::Vector3d d2 = (d_w + std::tan(angle) * axis).normalized();
      sim::RayHit h;
      if (!source_->caster().cast(o_w, d2, 200.0, h) || h.kind != sim::SurfaceKind::kBuilding ||
          h.normal.dot(hit.normal) < 0.999 || std::abs(hit.normal.dot(o_w + h.t * d2 - p_w)) > 0.02) {
        return false;
      }
    }
    return true;
  }

  static void evaluate() {
    cases_ = new std::vector<RayCase>();
    const double fx = intrinsics_["fx"].as<double>(), fy = intrinsics_["fy"].as<double>();
    const double cx = intrinsics_["cx"].as<double>(), cy = intrinsics_["cy"].as<double>();
    const int width = intrinsics_["width"].as<int>(), height = intrinsics_["height"].as<int>();
    double seconds = 0.0;
    for (const auto& [id, kf] : *keyframes_) {
      for (int v = 10; v < height; v += 20) {
        for (int u = 10; u < width; u += 20) {
          const Eigen::Vector3d d_c = Eigen::Vector3d((u - cx) / fx, (v - cy) / fy, 1.0).normalized();
          RayCase c = truthOf(kf, T_b_c_.p, T_b_c_.q * d_c);
          const auto t0 = std::chrono::steady_clock::now();
          c.answer = provider_->query(id, c.o_b, c.d_b, 60.0);
          seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          cases_->push_back(c);
        }
      }
    }
    microseconds_per_query_ = 1e6 * seconds / static_cast<double>(cases_->size());
  }

  static double median(std::vector<double> v) {
    if (v.empty()) return std::nan("");
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
  }

  static SimSource* source_;
  static std::map<KeyframeId, Keyframe>* keyframes_;
  static LidarDepthProvider* provider_;
  static std::vector<RayCase>* cases_;
  static Pose T_b_l_, T_b_c_;
  static YAML::Node intrinsics_;
  static double microseconds_per_query_;
};

SimSource* UrbanDepth::source_ = nullptr;
std::map<KeyframeId, Keyframe>* UrbanDepth::keyframes_ = nullptr;
LidarDepthProvider* UrbanDepth::provider_ = nullptr;
std::vector<UrbanDepth::RayCase>* UrbanDepth::cases_ = nullptr;
Pose UrbanDepth::T_b_l_, UrbanDepth::T_b_c_;
YAML::Node UrbanDepth::intrinsics_;
double UrbanDepth::microseconds_per_query_ = 0.0;

TEST_F(UrbanDepth, AnsweredRaysAgreeWithTheTruthWithinThreeSigma) {
  int answered = 0, within = 0, wrong_hit = 0;
  std::vector<double> errors, sigmas;
  for (const RayCase& c : *cases_) {
    if (c.answer.outcome != RayDepthOutcome::kAnswered) continue;
    ++answered;
    ASSERT_TRUE(std::isfinite(c.answer.depth_m) && std::isfinite(c.answer.sigma_m));
    ASSERT_GT(c.answer.depth_m, 0.0);
    ASSERT_LE(c.answer.depth_m, 60.0);
    ASSERT_GT(c.answer.sigma_m, 0.0);
    ASSERT_LT(c.answer.normal.dot(c.d_b), 0.0) << "the normal points towards the origin";
    if (!c.truth_hit) {
      ++wrong_hit;  // answered where the truth meets nothing: counts as outside 3σ
      continue;
    }
    const double error = c.answer.depth_m - c.truth_depth;
    within += std::abs(error) <= 3.0 * c.answer.sigma_m;
    errors.push_back(std::abs(error));
    sigmas.push_back(c.answer.sigma_m);
  }
  ASSERT_GT(answered, 500) << "too few answered rays for the statistics";
  const double share = static_cast<double>(within) / answered;
  std::cout << "[ info ] " << cases_->size() << " rays, " << answered << " answered ("
            << 100.0 * answered / static_cast<double>(cases_->size()) << " %), " << 100.0 * share
            << " % within 3 sigma, " << wrong_hit << " answered into the sky; median |error| "
            << 1e3 * median(errors) << " mm, median sigma " << 1e3 * median(sigmas) << " mm, "
            << microseconds_per_query_ << " us per query\n";
  EXPECT_GE(share, kWithinThreeSigma);
}

// With the suite's guess of T_b_l (the truth 2 cm and 0.5° off about every axis) the map sits
// off in b by far more than the fit's σ; told that uncertainty (depth.extrinsic_sigma_m, _deg),
// σ takes it in.
TEST_F(UrbanDepth, AnExtrinsicErrorIsInSigmaWhenTheProviderIsToldOfIt) {
  const YAML::Node config = YAML::LoadFile(std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban.yaml");
  const Pose guess = matrixPose(config["sensors"]["lidar0"]["T_b_l"]);
  RayDepthOptions fit_only = pluginOptions().depth;
  RayDepthOptions told = fit_only;
  told.extrinsic_sigma_m = 0.02;
  told.extrinsic_sigma_deg = 0.5;
  const auto share = [&](const RayDepthOptions& options, int* answered) {
    int within = 0;
    *answered = 0;
    for (const RayCase& c : *cases_) {
      const RayDepthResult r = depthAlongRay(keyframes_->at(c.kf).map_l, guess, c.o_b, c.d_b, 60.0, options);
      if (r.outcome != RayDepthOutcome::kAnswered) continue;
      ++*answered;
      within += c.truth_hit && std::abs(r.depth_m - c.truth_depth) <= 3.0 * r.sigma_m;
    }
    return *answered > 0 ? static_cast<double>(within) / *answered : 0.0;
  };
  int answered_fit = 0, answered_told = 0;
  const double fit = share(fit_only, &answered_fit), with = share(told, &answered_told);
  std::cout << "[ info ] the suite's guess of T_b_l: " << answered_fit << " answered, " << 100.0 * fit
            << " % within 3 sigma of the fit alone, " << 100.0 * with << " % told 2 cm and 0.5 deg\n";
  ASSERT_GT(answered_told, 500);
  EXPECT_LT(fit, 0.5) << "the guess should be off by more than the fit's sigma";
  EXPECT_GE(with, kWithinThreeSigma);
}

TEST_F(UrbanDepth, FacingWallsTheLidarSeesAreAnswered) {
  int facing = 0, answered = 0;
  std::map<RayDepthOutcome, int> why;
  for (const RayCase& c : *cases_) {
    if (!c.facing_wall_seen) continue;
    ++facing;
    answered += c.answer.outcome == RayDepthOutcome::kAnswered;
    ++why[c.answer.outcome];
  }
  ASSERT_GT(facing, 300) << "the scene should show facades";
  const double share = static_cast<double>(answered) / facing;
  std::cout << "[ info ] facing walls: " << facing << " rays, " << 100.0 * share << " % answered; not: too few "
            << why[RayDepthOutcome::kTooFewPoints] << ", not planar " << why[RayDepthOutcome::kNotPlanar]
            << ", grazing " << why[RayDepthOutcome::kGrazing] << ", out of range "
            << why[RayDepthOutcome::kOutOfRange] << "\n";
  EXPECT_GE(share, kFacingWallsAnswered);
}

TEST_F(UrbanDepth, RaysIntoTheSkyGetNothing) {
  const Eigen::Vector3d up_w(0, 0, 1);
  int sky = 0;
  for (const auto& [id, kf] : *keyframes_) {
    // Straight up, and 30° above the horizon ahead, to the left and to the right (the LiDAR's
    // beams reach 15°): no map point lies near those.
    const Eigen::Vector3d up_b = kf.T_w_b.q.inverse() * up_w;
    const Eigen::Vector3d forward_b = Eigen::Vector3d::UnitX();
    const Eigen::Vector3d left_b = up_b.cross(forward_b).normalized();
    for (const Eigen::Vector3d& along : {forward_b, left_b, Eigen::Vector3d(-left_b)}) {
      const Eigen::Vector3d level = (along - along.dot(up_b) * up_b).normalized();
      for (const Eigen::Vector3d& d_b :
           {up_b, Eigen::Vector3d((std::cos(M_PI / 6) * level + std::sin(M_PI / 6) * up_b).normalized())}) {
        const RayCase c = truthOf(kf, T_b_c_.p, d_b);
        if (c.truth_hit) continue;  // a facade or a crown above: not sky
        ++sky;
        EXPECT_FALSE(provider_->depthAlongRay(id, c.o_b, c.d_b, 60.0)) << "keyframe " << id;
      }
    }
  }
  EXPECT_GT(sky, 5);
  // Of the camera's grid, the rays the truth says meet nothing.
  int open = 0, answered = 0;
  for (const RayCase& c : *cases_) {
    if (c.truth_hit) continue;
    ++open;
    answered += c.answer.outcome == RayDepthOutcome::kAnswered;
  }
  std::cout << "[ info ] " << open << " grid rays into the sky, " << answered << " answered\n";
  EXPECT_LE(answered, open / 1000);  // a roof's edge in a far cone, at most
}

TEST_F(UrbanDepth, AnUnknownKeyframeOrAWallBehindTheOriginGetsNothing) {
  // A ray that is answered: the same from a keyframe the provider does not hold; and from a
  // point 1 m past the surface it met, going on (the surface is behind it, the building's
  // inside has no map point).
  int checked = 0;
  for (const RayCase& c : *cases_) {
    if (c.answer.outcome != RayDepthOutcome::kAnswered || !c.facing_wall_seen) continue;
    EXPECT_FALSE(provider_->depthAlongRay(c.kf + 1000, c.o_b, c.d_b, 60.0));
    EXPECT_FALSE(provider_->depthAlongRay(kNoKeyframe, c.o_b, c.d_b, 60.0));
    const Eigen::Vector3d past = c.o_b + (c.answer.depth_m + 1.0) * c.d_b;
    const std::optional<DepthEstimate> behind = provider_->depthAlongRay(c.kf, past, c.d_b, 60.0);
    EXPECT_FALSE(behind) << "keyframe " << c.kf << ": a surface " << (behind ? behind->depth_m : 0.0)
                         << " m on from behind a facade";
    if (++checked == 200) break;
  }
  EXPECT_EQ(checked, 200);
}

TEST_F(UrbanDepth, NanOrNonUnitDirectionsAreRefused) {
  const KeyframeId kf = keyframes_->begin()->first;
  const Eigen::Vector3d o = T_b_c_.p, d = Eigen::Vector3d::UnitX();
  const double nan = std::nan("");
  EXPECT_FALSE(provider_->depthAlongRay(kf, o, Eigen::Vector3d(nan, 0, 0), 60.0));
  EXPECT_FALSE(provider_->depthAlongRay(kf, Eigen::Vector3d(0, nan, 0), d, 60.0));
  EXPECT_FALSE(provider_->depthAlongRay(kf, o, d, -1.0));
  try {
    provider_->depthAlongRay(kf, o, Eigen::Vector3d(1.0, 0.2, 0.0), 60.0);
    ADD_FAILURE() << "a non-unit direction was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("keyframe " + std::to_string(kf)), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unit"), std::string::npos) << e.what();
  }
}

// A service registry of the kind the kernel gives (name → service; a taken name throws).
class Registry final : public ServiceRegistry {
 public:
  void offer(const std::string& name, std::shared_ptr<Service> service) override {
    if (!services_.emplace(name, std::move(service)).second) throw std::invalid_argument("taken: " + name);
  }
  std::shared_ptr<Service> find(const std::string& name) const override {
    const auto it = services_.find(name);
    return it == services_.end() ? nullptr : it->second;
  }

 private:
  std::map<std::string, std::shared_ptr<Service>> services_;
};

std::shared_ptr<LidarPlugin> configured(const std::string& name, const std::string& extra = "") {
  auto plugin = std::make_shared<LidarPlugin>();
  plugin->configure(YAML::Load("{T_b_l: {p: [0.04, -0.02, -0.06], q: [1, 0, 0, 0]}" + extra + "}"),
                    PluginContext{name, "sensors." + name, "", nullptr});
  return plugin;
}

TEST(LidarPluginDepth, TheFirstLidarOffersTheService) {
  Registry registry;
  const auto first = configured("lidar0");
  const auto second = configured("lidar1");
  first->initialize(SensorContext{"lidar0", nullptr, nullptr, &registry, nullptr});
  second->initialize(SensorContext{"lidar1", nullptr, nullptr, &registry, nullptr});  // no throw
  const std::shared_ptr<DepthProvider> found = registry.get<DepthProvider>();
  ASSERT_NE(found, nullptr);
  EXPECT_EQ(found, std::static_pointer_cast<DepthProvider>(first->depthProvider()));
  EXPECT_NE(found, std::static_pointer_cast<DepthProvider>(second->depthProvider()));
  // No keyframe is held yet: nothing.
  EXPECT_FALSE(found->depthAlongRay(0, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 50.0));
  // The options reach the provider.
  EXPECT_EQ(first->depthProvider()->options().min_support, RayDepthOptions{}.min_support);
}

TEST(LidarPluginDepth, DepthOptionsAreReadAndOfferCanBeTurnedOff) {
  Registry registry;
  const auto plugin = configured("lidar0", ", depth: {offer: false, radius_m: 0.5, min_support: 9}");
  plugin->initialize(SensorContext{"lidar0", nullptr, nullptr, &registry, nullptr});
  EXPECT_EQ(registry.find(DepthProvider::kName), nullptr);
  ASSERT_NE(plugin->depthProvider(), nullptr);
  EXPECT_DOUBLE_EQ(plugin->depthProvider()->options().radius_m, 0.5);
  EXPECT_EQ(plugin->depthProvider()->options().min_support, 9);
}

TEST(LidarPluginDepth, AProviderOutlivingItsPluginAnswersNothing) {
  Registry registry;
  std::shared_ptr<DepthProvider> kept;
  {
    const auto plugin = configured("lidar0");
    plugin->initialize(SensorContext{"lidar0", nullptr, nullptr, &registry, nullptr});
    kept = registry.get<DepthProvider>();
  }
  ASSERT_NE(kept, nullptr);
  EXPECT_FALSE(kept->depthAlongRay(0, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 50.0));
}

}  // namespace
}  // namespace vilog::lidar
