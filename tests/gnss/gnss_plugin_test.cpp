// The gnss plugin through fakes of the graph: parameters (with the conformance kit), exact fix
// timing, pending until the IMU is initialised, the heading alignment through transformWorld,
// a second receiver joining the aligned (or declared) world,
// bad input, the lever-arm block and the report.
#include "gnss_plugin.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gnss_factor.h"
#include "gnss_fakes.h"
#include "vilog/conformance/parameter_checks.h"
#include "vilog/errors.h"
#include "vilog/parameters.h"
#include "vilog/so3.h"

namespace vilog::gnss {
namespace {

using testing::CapturingLogger;
using testing::FakeBatch;
using testing::FakeGraph;

constexpr double kPi = 3.14159265358979323846;
constexpr double kLat = 30.528, kLon = 114.356, kH = 20.0;
constexpr Timestamp kStart = 1'000'000'000'000LL;  // 1000 s
const Eigen::Vector3d kLever(0.0, -0.07, -0.365);

Timestamp at(double seconds) { return kStart + fromSeconds(seconds); }

// The truth in ENU: 1.5 m/s east for 14 s, then north; front-right-down body, level.
Pose truthEnu(Timestamp t) {
  const double s = toSeconds(t - kStart);
  Eigen::Vector3d p;
  double yaw;
  if (s <= 14.0) {
    p = Eigen::Vector3d(1.5 * s, 0.0, 0.1);
    yaw = 0.0;
  } else {
    p = Eigen::Vector3d(21.0, 1.5 * (s - 14.0), 0.1);
    yaw = kPi / 2;
  }
  const Eigen::Matrix3d R = so3::rotZ(yaw) * Eigen::Vector3d(1, -1, -1).asDiagonal();
  return Pose(p, Eigen::Quaterniond(R));
}

// The estimator's frame before alignment: T_old_enu with yaw −73° and an offset.
Pose T_enu_old() {
  return Pose(Eigen::Vector3d(104.0, -37.5, 2.25),
              Eigen::Quaterniond(Eigen::AngleAxisd(73.0 * kPi / 180.0, Eigen::Vector3d::UnitZ())));
}

GnssFix fixAt(double seconds, double dt_s = 0.0,
              const Eigen::Vector3d& offset = Eigen::Vector3d::Zero(),
              const Eigen::Vector3d& lever = kLever) {
  // The receiver stamps the antenna position at t_true = stamp + dt.
  const Timestamp stamp = at(seconds);
  const Pose T = truthEnu(stamp + fromSeconds(dt_s));
  const Eigen::Vector3d p = T * lever + offset;
  GeographicLib::LocalCartesian local(kLat, kLon, kH);
  GnssFix fix;
  fix.stamp = stamp;
  local.Reverse(p.x(), p.y(), p.z(), fix.lat_deg, fix.lon_deg, fix.h_m);
  fix.cov_enu = Eigen::Vector3d(0.05 * 0.05, 0.05 * 0.05, 0.1 * 0.1).asDiagonal();
  fix.status = 4;
  return fix;
}

class GnssPluginTest : public ::testing::Test {
 protected:
  void SetUp() override {
    graph_.pose_at = [](Timestamp t) { return T_enu_old().inverse() * truthEnu(t); };
  }

  // Configures (through validateParameters, as the kernel does) and initialises.
  void start(const std::string& yaml) {
    const ParamSchema schema = plugin_.parameters();
    const YAML::Node params = validateParameters(YAML::Load(yaml), schema, "sensors.gnss0");
    PluginContext pc{"gnss0", "sensors.gnss0", "", &log_};
    plugin_.configure(params, pc);
    SensorContext sc{"gnss0", &registry_, &graph_, nullptr, &log_};
    plugin_.initialize(sc);
  }

  const std::string kOrigin = "origin: {lat_deg: 30.528, lon_deg: 114.356, h_m: 20.0}";
  kernel::StateRegistryImpl registry_;
  FakeGraph graph_{registry_};
  CapturingLogger log_;
  GnssPlugin plugin_;
};

TEST(GnssPluginParameters, ConformanceKit) {
  conformance::ParameterCheckOptions options;
  options.config_path = "sensors.gnss0";
  options.instance = "gnss0";
  options.configure_must_check_values = true;
  conformance::Report report;
  const YAML::Node validated =
      conformance::checkParameters([] { return std::make_shared<GnssPlugin>(); }, options, report);
  EXPECT_TRUE(report.allPassed()) << report.format();
  EXPECT_TRUE(validated.IsMap());
  EXPECT_EQ(report.outcomeOf("parameters.out_of_range"), conformance::Outcome::kPass);
}

TEST(GnssPluginParameters, DefaultsAndOrigin) {
  GnssPlugin plugin;
  const YAML::Node params = validateParameters(YAML::Node(), plugin.parameters(), "sensors.gnss0");
  plugin.configure(params, PluginContext{"gnss0", "sensors.gnss0", "", nullptr});
  EXPECT_FALSE(plugin.options().origin.has_value());  // first_fix
  EXPECT_TRUE(plugin.options().lever_arm.isApprox(kLever));
  EXPECT_DOUBLE_EQ(plugin.options().keyframe_tolerance_s, 0.005);
  EXPECT_DOUBLE_EQ(plugin.options().heading_min_track_m, 20.0);
  EXPECT_DOUBLE_EQ(plugin.options().heading_max_rms_m, 3.0);
  EXPECT_DOUBLE_EQ(plugin.options().min_sigma_m, 0.01);
  EXPECT_EQ(plugin.options().heading_min_fixes, 5);
  EXPECT_FALSE(plugin.options().estimate_lever_arm);
  EXPECT_EQ(plugin.modality(), 'G');
}

TEST(GnssPluginParameters, BadOriginNamesTheKey) {
  const auto expectKey = [](const std::string& yaml, const std::string& key) {
    GnssPlugin plugin;
    try {
      const YAML::Node params =
          validateParameters(YAML::Load(yaml), plugin.parameters(), "sensors.gnss0");
      plugin.configure(params, PluginContext{"gnss0", "sensors.gnss0", "", nullptr});
      ADD_FAILURE() << "no ConfigError for " << yaml;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.keyPath(), key) << yaml << ": " << e.what();
    }
  };
  expectKey("{origin: last_fix}", "sensors.gnss0.origin");
  expectKey("{origin: [1, 2, 3]}", "sensors.gnss0.origin");
  expectKey("{origin: {lat_deg: 95, lon_deg: 114, h_m: 0}}", "sensors.gnss0.origin.lat_deg");
  expectKey("{origin: {lat_deg: 30, lon_deg: 114}}", "sensors.gnss0.origin.h_m");
  expectKey("{origin: {lat_deg: 30, lon_deg: 114, h_m: 0, alt: 3}}", "sensors.gnss0.origin.alt");
  expectKey("{origin: {lat_deg: north, lon_deg: 114, h_m: 0}}", "sensors.gnss0.origin.lat_deg");
}

TEST_F(GnssPluginTest, FixBetweenKeyframesRequestsItsTrueTime) {
  start("{dt_s: 0.1, " + kOrigin + "}");
  graph_.addKeyframe(at(0.0));
  graph_.addKeyframe(at(1.0));
  plugin_.consume(fixAt(0.37, 0.1));
  ASSERT_EQ(graph_.requests.size(), 1u);
  EXPECT_EQ(graph_.requests[0].first, at(0.47));  // stamp + dt, exactly
  EXPECT_EQ(graph_.requests[0].second, fromSeconds(0.005));
  // A keyframe was made between the two, at the fix's true time.
  const auto keyframes = graph_.keyframes();
  ASSERT_EQ(keyframes.size(), 3u);
  EXPECT_EQ(keyframes[1].stamp, at(0.47));
  EXPECT_EQ(keyframes[1].id, 2);
  EXPECT_EQ(plugin_.readyUntil(), kTimestampMax);  // has its keyframe: nothing holds the window
  // A fix within the tolerance of an existing keyframe reuses it.
  plugin_.consume(fixAt(0.898, 0.1));
  EXPECT_EQ(graph_.requests.back().first, at(0.998));
  EXPECT_EQ(graph_.keyframes().size(), 3u);
}

TEST_F(GnssPluginTest, PendingUntilTheImuIsInitialised) {
  start("{align_heading: false, " + kOrigin + "}");
  graph_.initialized = false;
  plugin_.consume(fixAt(2.37));
  EXPECT_EQ(plugin_.pendingCount(), 1u);
  EXPECT_EQ(plugin_.readyUntil(), at(2.37));
  FakeBatch batch;
  plugin_.emit(batch);
  EXPECT_TRUE(batch.factors.empty());
  EXPECT_EQ(plugin_.readyUntil(), at(2.37));
  // Initialised, but the IMU data does not reach the fix yet: still waiting.
  graph_.initialized = true;
  graph_.imu_until = at(2.0);
  plugin_.emit(batch);
  EXPECT_TRUE(batch.factors.empty());
  EXPECT_EQ(plugin_.readyUntil(), at(2.37));
  // The IMU got there: the retry in emit() gives the keyframe, and the factor comes in the
  // next window (the IMU factor across the new keyframe is split only then).
  graph_.imu_until = at(3.0);
  plugin_.emit(batch);
  EXPECT_TRUE(batch.factors.empty());
  EXPECT_EQ(graph_.keyframes().size(), 1u);
  EXPECT_EQ(plugin_.readyUntil(), kTimestampMax);
  plugin_.emit(batch);
  ASSERT_EQ(batch.factors.size(), 1u);
  EXPECT_EQ(plugin_.readyUntil(), kTimestampMax);
  EXPECT_EQ(graph_.requests.back().first, at(2.37));
  EXPECT_EQ(batch.factors[0]->keyframe(), graph_.keyframes()[0].id);
  EXPECT_EQ(log_.warnings(), 0);
}

TEST_F(GnssPluginTest, FixBeforeTheWindowIsDroppedWithAWarning) {
  start("{align_heading: false, " + kOrigin + "}");
  graph_.initialized = false;
  plugin_.consume(fixAt(1.37));
  graph_.initialized = true;
  graph_.addKeyframe(at(5.0));  // the IMU initialised after its static start, at 5 s
  FakeBatch batch;
  plugin_.emit(batch);
  EXPECT_TRUE(batch.factors.empty());
  EXPECT_EQ(plugin_.pendingCount(), 0u);
  EXPECT_EQ(plugin_.readyUntil(), kTimestampMax);
  EXPECT_EQ(log_.warningsWith(formatSeconds(at(1.37))), 1);
  EXPECT_EQ(log_.warningsWith("before the window"), 1);
}

TEST_F(GnssPluginTest, AlignedWorldGivesZeroResidualFactors) {
  start("{align_heading: false, " + kOrigin + "}");
  graph_.pose_at = truthEnu;  // the world is ENU already
  FakeBatch batch;
  for (int k = 0; k < 5; ++k) plugin_.consume(fixAt(k + 0.37));
  plugin_.emit(batch);
  ASSERT_EQ(batch.factors.size(), 5u);
  for (const auto& factor : batch.factors) {
    ASSERT_EQ(factor->blocks().size(), 1u);
    const double* params[] = {registry_.find(factor->blocks()[0])};
    Eigen::Vector3d e;
    ASSERT_TRUE(factor->evaluate(params, e.data(), nullptr));
    EXPECT_LT(e.norm(), 1e-6);  // whitened: in σ (5 cm)
  }
  EXPECT_TRUE(graph_.transforms.empty());
}

// Feeds 1 Hz fixes over [0, 30] s, emitting after each, marginalising beyond `window` keyframes.
struct RunResult {
  std::vector<std::shared_ptr<const Factor>> factors;
  int emitted_before_alignment = 0;
};

RunResult feed(GnssPlugin& plugin, FakeGraph& graph, std::size_t window, int outlier_at = -1) {
  RunResult result;
  FakeBatch batch;
  for (int k = 0; k <= 29; ++k) {
    const Eigen::Vector3d offset =
        k == outlier_at ? Eigen::Vector3d(9.0, -12.0, 0.0) : Eigen::Vector3d::Zero();
    plugin.consume(fixAt(k + 0.37, 0.0, offset));
    const bool was_aligned = plugin.headingAligned();
    plugin.emit(batch);
    if (!was_aligned && !plugin.headingAligned()) {
      result.emitted_before_alignment += static_cast<int>(batch.factors.size());
    }
    while (graph.keyframes().size() > window) graph.marginalizeOldest(plugin);
  }
  result.factors = batch.factors;
  return result;
}

void expectTransformIsTheTruth(const FakeGraph& graph) {
  ASSERT_EQ(graph.transforms.size(), 1u);
  const Pose& T = graph.transforms[0];
  EXPECT_LT(T.q.angularDistance(T_enu_old().q), 1e-6);
  EXPECT_LT((T.p - T_enu_old().p).norm(), 1e-6);
}

TEST_F(GnssPluginTest, HeadingAlignmentThroughTransformWorld) {
  start("{" + kOrigin + "}");
  const RunResult run = feed(plugin_, graph_, 1000);
  EXPECT_EQ(run.emitted_before_alignment, 0);
  ASSERT_TRUE(plugin_.headingAligned());
  expectTransformIsTheTruth(graph_);
  EXPECT_NEAR(plugin_.headingYaw(), 73.0 * kPi / 180.0, 1e-6);
  // The track reaches 20 m of span at the fix of 13.37 s (20.06 m from the first): aligned then,
  // and every fix became a factor, each consistent with the re-expressed estimate.
  EXPECT_EQ(run.factors.size(), 30u);
  for (const auto& factor : run.factors) {
    EXPECT_EQ(factor->modality(), 'G');
    const double* params[] = {registry_.find(factor->blocks()[0])};
    Eigen::Vector3d e;
    ASSERT_TRUE(factor->evaluate(params, e.data(), nullptr));
    EXPECT_LT(e.norm(), 1e-4);
  }
  // report(): origin, aligned, yaw in degrees.
  bool saw_yaw = false, saw_aligned = false;
  for (const ReportValue& value : plugin_.report()) {
    if (value.key == "gnss0.heading_yaw_deg") {
      saw_yaw = true;
      EXPECT_NEAR(value.values.at(0), 73.0, 1e-4);
    }
    if (value.key == "gnss0.heading_aligned") {
      saw_aligned = true;
      EXPECT_EQ(value.values.at(0), 1.0);
    }
    if (value.key == "gnss0.origin") {
      EXPECT_NEAR(value.values.at(0), kLat, 1e-12);
    }
  }
  EXPECT_TRUE(saw_yaw && saw_aligned);
}

TEST_F(GnssPluginTest, AlignmentWaitsForTheTrackAndForKeyframes) {
  start("{" + kOrigin + "}");
  FakeBatch batch;
  for (int k = 0; k <= 10; ++k) {  // 15 m: not enough
    plugin_.consume(fixAt(k + 0.37));
    plugin_.emit(batch);
  }
  EXPECT_FALSE(plugin_.headingAligned());
  EXPECT_TRUE(batch.factors.empty());
  EXPECT_TRUE(graph_.transforms.empty());
  EXPECT_EQ(plugin_.readyUntil(), kTimestampMax);  // waiting for the heading holds nothing back
  // The graph refuses once: no alignment, factors still wait, retried next window.
  graph_.refuse_transform = true;
  for (int k = 11; k <= 14; ++k) {
    plugin_.consume(fixAt(k + 0.37));
    plugin_.emit(batch);
  }
  EXPECT_FALSE(plugin_.headingAligned());
  EXPECT_TRUE(batch.factors.empty());
  EXPECT_GE(log_.warningsWith("refused"), 1);
  graph_.refuse_transform = false;
  plugin_.emit(batch);
  EXPECT_TRUE(plugin_.headingAligned());
  EXPECT_EQ(batch.factors.size(), 15u);
}

TEST_F(GnssPluginTest, AlignmentUsesKeyframesThatLeftTheWindow) {
  start("{" + kOrigin + "}");
  const RunResult run = feed(plugin_, graph_, 6);  // 6 keyframes ≈ 7.5 m of track in the window
  ASSERT_TRUE(plugin_.headingAligned());
  ASSERT_EQ(graph_.transforms.size(), 1u);
  EXPECT_LT(graph_.transforms[0].q.angularDistance(T_enu_old().q), 1e-6);
  // The fixes whose keyframe left before the alignment are not factors; later ones are.
  EXPECT_GT(run.factors.size(), 10u);
  EXPECT_LT(run.factors.size(), 30u);
}

TEST_F(GnssPluginTest, OutlierAtAlignmentTimeIsDropped) {
  start("{" + kOrigin + "}");
  const RunResult run = feed(plugin_, graph_, 1000, /*outlier_at=*/6);
  ASSERT_TRUE(plugin_.headingAligned());
  expectTransformIsTheTruth(graph_);
  EXPECT_EQ(run.factors.size(), 29u);
  EXPECT_EQ(log_.warningsWith(formatSeconds(at(6.37)) + " dropped: rejected as an outlier"), 1);
}

TEST_F(GnssPluginTest, BadInputGivesNoFactorAndAWarning) {
  start("{align_heading: false, " + kOrigin + "}");
  graph_.pose_at = truthEnu;
  GnssFix nan_lat = fixAt(1.37);
  nan_lat.lat_deg = std::nan("");
  GnssFix no_solution = fixAt(2.37);
  no_solution.status = 0;
  GnssFix not_pd = fixAt(3.37);
  not_pd.cov_enu(2, 2) = -0.01;
  GnssFix nan_cov = fixAt(4.37);
  nan_cov.cov_enu(0, 0) = std::nan("");
  const GnssFix good = fixAt(5.37);
  const GnssFix older = fixAt(4.9);
  for (const GnssFix& fix : {nan_lat, no_solution, not_pd, nan_cov, good, older}) {
    EXPECT_NO_THROW(plugin_.consume(fix));
  }
  for (const GnssFix& fix : {nan_lat, no_solution, not_pd, nan_cov, older}) {
    EXPECT_EQ(log_.warningsWith(formatSeconds(fix.stamp)), 1) << formatSeconds(fix.stamp);
  }
  EXPECT_EQ(log_.warningsWith("older than the previous"), 1);
  FakeBatch batch;
  plugin_.emit(batch);
  ASSERT_EQ(batch.factors.size(), 1u);  // only the good one
  const double* params[] = {registry_.find(batch.factors[0]->blocks()[0])};
  Eigen::Vector3d e;
  ASSERT_TRUE(batch.factors[0]->evaluate(params, e.data(), nullptr));
  EXPECT_TRUE(e.allFinite());
  EXPECT_EQ(plugin_.readyUntil(), kTimestampMax);
  // Another payload type is a wiring error: InputError naming the stamp.
  ImuSample imu;
  imu.stamp = at(6.0);
  try {
    plugin_.consume(imu);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(formatSeconds(at(6.0))), std::string::npos);
  }
}

TEST_F(GnssPluginTest, CovarianceFloor) {
  start("{align_heading: false, min_sigma_m: 0.2, " + kOrigin + "}");
  graph_.pose_at = truthEnu;
  plugin_.consume(fixAt(1.37));  // σ 5 cm / 10 cm, floored to 20 cm
  FakeBatch batch;
  plugin_.emit(batch);
  ASSERT_EQ(batch.factors.size(), 1u);
  const auto* factor = dynamic_cast<const GnssFactor*>(batch.factors[0].get());
  ASSERT_NE(factor, nullptr);
  const Eigen::Matrix3d information =
      factor->sqrtInformation().transpose() * factor->sqrtInformation();
  EXPECT_TRUE(information.isApprox(Eigen::Matrix3d::Identity() / 0.04, 1e-9)) << information;
}

TEST_F(GnssPluginTest, FirstFixOriginAndReport) {
  start("{align_heading: false}");
  graph_.pose_at = truthEnu;
  const GnssFix first = fixAt(0.37);
  plugin_.consume(first);
  FakeBatch batch;
  plugin_.emit(batch);
  ASSERT_EQ(batch.factors.size(), 1u);
  const auto* factor = dynamic_cast<const GnssFactor*>(batch.factors[0].get());
  EXPECT_LT(factor->measurement().norm(), 1e-9);  // the first fix is the ENU origin
  bool saw_origin = false;
  for (const ReportValue& value : plugin_.report()) {
    if (value.key == "gnss0.origin") {
      saw_origin = true;
      EXPECT_DOUBLE_EQ(value.values.at(0), first.lat_deg);
      EXPECT_DOUBLE_EQ(value.values.at(1), first.lon_deg);
    }
  }
  EXPECT_TRUE(saw_origin);
}

TEST_F(GnssPluginTest, EstimatedLeverArm) {
  start("{align_heading: false, estimate_lever_arm: true, lever_arm: [0.1, 0.0, -0.3], " + kOrigin +
        "}");
  graph_.pose_at = truthEnu;
  const BlockInfo* info = registry_.info("calib/gnss0/lever_arm");
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(info->owner, "gnss0");
  EXPECT_EQ(info->ambient_size, 3);
  plugin_.consume(fixAt(1.37));
  FakeBatch batch;
  plugin_.emit(batch);
  ASSERT_EQ(batch.factors.size(), 2u);  // the prior (P) and the fix (G)
  EXPECT_EQ(batch.factors[0]->modality(), 'P');
  EXPECT_EQ(batch.factors[1]->blocks().size(), 2u);
  EXPECT_EQ(batch.factors[1]->blocks()[1], "calib/gnss0/lever_arm");
  plugin_.emit(batch);
  EXPECT_EQ(batch.factors.size(), 2u);  // the prior only once
  // At the true lever arm the fix factor vanishes.
  double* l = registry_.find("calib/gnss0/lever_arm");
  for (int i = 0; i < 3; ++i) l[i] = kLever[i];
  const double* params[] = {registry_.find(batch.factors[1]->blocks()[0]), l};
  Eigen::Vector3d e;
  ASSERT_TRUE(batch.factors[1]->evaluate(params, e.data(), nullptr));
  EXPECT_LT(e.norm(), 1e-6);
  bool saw = false;
  for (const ReportValue& value : plugin_.report()) {
    if (value.key == "gnss0.lever_arm") {
      saw = true;
      EXPECT_DOUBLE_EQ(value.values.at(2), kLever.z());
    }
  }
  EXPECT_TRUE(saw);
}

// --- the world frame: aligned once, joined by every later receiver ---

const Eigen::Vector3d kLever1(0.0, 0.43, -0.365);  // a second antenna, 0.5 m to the right

// The report value `key` of a plugin, if it reports one.
std::optional<std::vector<double>> reported(const GnssPlugin& plugin, const std::string& key) {
  for (const ReportValue& value : plugin.report()) {
    if (value.key == key) return value.values;
  }
  return std::nullopt;
}

// Whitened residual norm of a GNSS factor at the registry's current values.
double residualNorm(const kernel::StateRegistryImpl& registry, const Factor& factor) {
  std::vector<const double*> params;
  for (const std::string& block : factor.blocks()) params.push_back(registry.find(block));
  Eigen::Vector3d e;
  if (!factor.evaluate(params.data(), e.data(), nullptr)) return std::nan("");
  return e.norm();
}

// Two receivers on one graph (gnss0 before gnss1, as in the config's order), each with its own
// logger; the graph tells both of a world change, as the kernel does.
class TwoReceiversTest : public ::testing::Test {
 protected:
  void SetUp() override {
    graph_.pose_at = [](Timestamp t) { return T_enu_old().inverse() * truthEnu(t); };
  }
  void start(GnssPlugin& plugin, const std::string& name, CapturingLogger& log,
             const std::string& yaml) {
    const YAML::Node params =
        validateParameters(YAML::Load(yaml), plugin.parameters(), "sensors." + name);
    plugin.configure(params, PluginContext{name, "sensors." + name, "", &log});
    plugin.initialize(SensorContext{name, &registry_, &graph_, nullptr, &log});
    graph_.sensors.push_back(&plugin);
  }
  // Fix k (at k + 0.37 s) of both receivers, then one window's emits.
  void step(int k) {
    gnss0_.consume(fixAt(k + 0.37));
    gnss1_.consume(fixAt(k + 0.37, 0.0, Eigen::Vector3d::Zero(), kLever1));
    gnss0_.emit(batch0_);
    gnss1_.emit(batch1_);
  }

  const std::string kOrigin = "origin: {lat_deg: 30.528, lon_deg: 114.356, h_m: 20.0}";
  const std::string kOtherOrigin = "origin: {lat_deg: 30.529, lon_deg: 114.357, h_m: 25.0}";
  kernel::StateRegistryImpl registry_;
  FakeGraph graph_{registry_};
  CapturingLogger log0_, log1_;
  GnssPlugin gnss0_, gnss1_;
  FakeBatch batch0_, batch1_;
};

// Issue #8: the second receiver used to align the world again after the first had (a second
// transform fitted on its own few fixes). It joins instead: one transform, at gnss0's origin.
TEST_F(TwoReceiversTest, SecondReceiverJoinsTheWorldTheFirstAligned) {
  start(gnss0_, "gnss0", log0_, "{" + kOrigin + "}");
  start(gnss1_, "gnss1", log1_, "{lever_arm: [0.0, 0.43, -0.365], " + kOrigin + "}");
  for (int k = 0; k <= 29; ++k) step(k);
  ASSERT_EQ(graph_.transforms.size(), 1u) << "gnss1 asked for a world transform too";
  expectTransformIsTheTruth(graph_);
  EXPECT_TRUE(graph_.world.enu);
  EXPECT_DOUBLE_EQ(graph_.world.origin.lat_deg, kLat);  // the aligning receiver's origin
  EXPECT_TRUE(gnss0_.headingAligned());
  EXPECT_FALSE(gnss0_.joinedWorld());
  EXPECT_TRUE(gnss1_.headingAligned());
  EXPECT_TRUE(gnss1_.joinedWorld());
  EXPECT_EQ(log1_.warnings(), 0);
  EXPECT_EQ(log0_.warningsWith("refused"), 0);
  // gnss0 aligned at its fix of 14.37 s (the first 20 m of span): every one of its fixes is a
  // factor. gnss1 joined in that window; its fixes on the keyframes then in the window are not
  // used, the later 15 are, each consistent with its own lever arm in the aligned world.
  EXPECT_EQ(batch0_.factors.size(), 30u);
  ASSERT_EQ(batch1_.factors.size(), 15u);
  for (const auto& factor : batch1_.factors) {
    EXPECT_GT(graph_.keyframe(factor->keyframe())->stamp, at(14.37));
    EXPECT_LT(residualNorm(registry_, *factor), 1e-4);
  }
  // The reports say who aligned: gnss0 (its yaw), gnss1 joined.
  EXPECT_EQ(reported(gnss0_, "gnss0.joined_world"), std::vector<double>{0.0});
  EXPECT_EQ(reported(gnss1_, "gnss1.joined_world"), std::vector<double>{1.0});
  EXPECT_EQ(reported(gnss1_, "gnss1.heading_aligned"), std::vector<double>{1.0});
  EXPECT_TRUE(reported(gnss0_, "gnss0.heading_yaw_deg").has_value());
  EXPECT_FALSE(reported(gnss1_, "gnss1.heading_yaw_deg").has_value());
  EXPECT_FALSE(reported(gnss1_, "gnss1.heading_fit_rms_m").has_value());
}

TEST_F(TwoReceiversTest, AnotherConfiguredOriginIsOverriddenWithAWarningNamingBoth) {
  start(gnss0_, "gnss0", log0_, "{" + kOrigin + "}");
  start(gnss1_, "gnss1", log1_, "{lever_arm: [0.0, 0.43, -0.365], " + kOtherOrigin + "}");
  for (int k = 0; k <= 20; ++k) step(k);
  ASSERT_EQ(graph_.transforms.size(), 1u);
  EXPECT_EQ(log1_.warnings(), 1);
  EXPECT_EQ(log1_.warningsWith("lat 30.529000000 deg"), 1);
  EXPECT_EQ(log1_.warningsWith("lat 30.528000000 deg"), 1);
  EXPECT_EQ(reported(gnss1_, "gnss1.origin"), (std::vector<double>{kLat, kLon, kH}));
  ASSERT_FALSE(batch1_.factors.empty());
  for (const auto& factor : batch1_.factors) EXPECT_LT(residualNorm(registry_, *factor), 1e-4);
}

// A fix converted at the joiner's own (first-fix) origin while it waited for its keyframe is
// converted again at the world's origin when the receiver joins.
TEST_F(TwoReceiversTest, AWaitingFixIsConvertedAgainAtTheWorldsOrigin) {
  start(gnss0_, "gnss0", log0_, "{" + kOrigin + "}");
  start(gnss1_, "gnss1", log1_, "{lever_arm: [0.0, 0.43, -0.365]}");  // origin: first_fix
  for (int k = 0; k <= 13; ++k) step(k);
  ASSERT_TRUE(graph_.transforms.empty());
  graph_.imu_until = at(14.0);  // gnss1's fix of 14.37 s finds no keyframe yet
  gnss1_.consume(fixAt(14.37, 0.0, Eigen::Vector3d::Zero(), kLever1));
  EXPECT_EQ(gnss1_.readyUntil(), at(14.37));
  graph_.imu_until = kTimestampMax;
  gnss0_.consume(fixAt(14.37));  // the keyframe at 14.37 s; the track spans 20 m: aligned
  gnss0_.emit(batch0_);
  ASSERT_EQ(graph_.transforms.size(), 1u);
  ASSERT_TRUE(gnss1_.joinedWorld());
  EXPECT_EQ(reported(gnss1_, "gnss1.origin"), (std::vector<double>{kLat, kLon, kH}));
  gnss1_.emit(batch1_);  // its keyframe now (made in emit: the factor comes a window later)
  EXPECT_TRUE(batch1_.factors.empty());
  gnss1_.emit(batch1_);
  ASSERT_EQ(batch1_.factors.size(), 1u);
  EXPECT_EQ(graph_.keyframe(batch1_.factors[0]->keyframe())->stamp, at(14.37));
  EXPECT_LT(residualNorm(registry_, *batch1_.factors[0]), 1e-4);
}

TEST_F(TwoReceiversTest, AlignHeadingFalseDeclaresTheWorldAndALaterReceiverJoinsIt) {
  graph_.pose_at = truthEnu;  // the estimator's start is ENU, as align_heading: false says
  start(gnss0_, "gnss0", log0_, "{align_heading: false, " + kOrigin + "}");
  ASSERT_TRUE(graph_.world.enu);  // declared in initialize(), at its configured origin
  EXPECT_DOUBLE_EQ(graph_.world.origin.lat_deg, kLat);
  EXPECT_FALSE(gnss0_.joinedWorld());
  start(gnss1_, "gnss1", log1_, "{lever_arm: [0.0, 0.43, -0.365], " + kOrigin + "}");
  EXPECT_TRUE(gnss1_.joinedWorld());  // align_heading: true, but the world is ENU already
  for (int k = 0; k <= 4; ++k) step(k);
  EXPECT_TRUE(graph_.transforms.empty());
  EXPECT_EQ(batch0_.factors.size(), 5u);
  ASSERT_EQ(batch1_.factors.size(), 5u);
  for (const auto& factor : batch1_.factors) EXPECT_LT(residualNorm(registry_, *factor), 1e-4);
  EXPECT_EQ(log0_.warnings() + log1_.warnings(), 0);
}

TEST_F(TwoReceiversTest, ASecondDeclarationAtAnotherOriginJoinsTheFirstWithAWarning) {
  graph_.pose_at = truthEnu;
  start(gnss0_, "gnss0", log0_, "{align_heading: false, " + kOrigin + "}");
  start(gnss1_, "gnss1", log1_,
        "{align_heading: false, lever_arm: [0.0, 0.43, -0.365], " + kOtherOrigin + "}");
  EXPECT_DOUBLE_EQ(graph_.world.origin.lat_deg, kLat);  // the first declaration stands
  EXPECT_TRUE(gnss1_.joinedWorld());
  EXPECT_EQ(log1_.warningsWith("align_heading: false"), 1);
  EXPECT_EQ(log1_.warningsWith("lat 30.529000000 deg"), 1);
  EXPECT_EQ(log1_.warningsWith("lat 30.528000000 deg"), 1);
  for (int k = 0; k <= 4; ++k) step(k);
  ASSERT_EQ(batch1_.factors.size(), 5u);
  for (const auto& factor : batch1_.factors) EXPECT_LT(residualNorm(registry_, *factor), 1e-4);
}

TEST_F(GnssPluginTest, AlignHeadingFalseWithFirstFixDeclaresAtTheFirstFix) {
  start("{align_heading: false}");
  EXPECT_FALSE(graph_.world.enu);
  const GnssFix first = fixAt(0.37);
  plugin_.consume(first);
  ASSERT_TRUE(graph_.world.enu);
  EXPECT_DOUBLE_EQ(graph_.world.origin.lat_deg, first.lat_deg);
  EXPECT_DOUBLE_EQ(graph_.world.origin.h_m, first.h_m);
  EXPECT_TRUE(plugin_.headingAligned());
  EXPECT_FALSE(plugin_.joinedWorld());
}

}  // namespace
}  // namespace vilog::gnss
