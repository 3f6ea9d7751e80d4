// The run loop over an assembled run made of in-test plugins: measurements reach their own
// sensor, keyframes are made on schedule, windows are solved and written; ground truth reaches
// only the metrics (the trajectory is byte-identical without it); a sensor that throws in
// consume() fails its window and the run goes on.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "graph_test_util.h"
#include "pipeline/estimator_run.h"

namespace vilog::kernel::test {
namespace {

namespace fs = std::filesystem;

class VectorSource final : public SourcePlugin {
 public:
  ParamSchema parameters() const override { return {}; }
  void configure(const YAML::Node&, const PluginContext&) override {}
  void open(const SourceContext&) override { next_ = 0; }
  bool next(Measurement& out) override {
    if (next_ >= data.size()) return false;
    out = data[next_++];
    return true;
  }
  std::optional<std::pair<Timestamp, Timestamp>> timeSpan() const override {
    return std::make_pair(Timestamp{0}, seconds(3.0));
  }
  bool hasGroundTruth() const override { return !truth.empty(); }
  std::vector<GroundTruthPose> groundTruth() const override { return truth; }
  std::vector<Measurement> data;
  std::vector<GroundTruthPose> truth;
  std::size_t next_ = 0;
};

std::string readFile(const fs::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

struct RunSetup {
  explicit RunSetup(const std::string& out, bool with_truth) {
    run.effective = YAML::Load(
        "estimator: {window: 3, lm_iterations: [2, 2], marginalize: true, threads: 1,\n"
        "            keyframe: {min_interval_s: 0.05, max_interval_s: 0.5,\n"
        "                       min_translation_m: 100, min_rotation_deg: 90}}\n"
        "output: {dir: " + out + "}\n");
    run.output_dir = out;
    source = std::make_shared<VectorSource>();
    for (int i = 0; i <= 300; ++i) {
      source->data.push_back(Measurement{"imu0", ImuSample{seconds(0.01 * i), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}});
      if (i % 100 == 70) source->data.push_back(Measurement{"gnss0", GnssFix{seconds(0.01 * i)}});
      if (i == 120) source->data.push_back(Measurement{"ghost", GnssFix{seconds(0.01 * i)}});
    }
    if (with_truth) {
      for (int i = 0; i <= 30; ++i) {
        const double t = 0.1 * i;
        source->truth.push_back(
            {seconds(t), Pose(Eigen::Vector3d(std::cos(t), std::sin(t), 0.1 * t),
                              Eigen::Quaterniond::Identity())});
      }
    }
    run.source = source;
    imu = std::make_shared<HookSensor>(modality::kImu);
    gnss = std::make_shared<HookSensor>(modality::kGnss);
    imu->on_initialize = [this](const SensorContext& c) {
      propagation = std::make_shared<FakePropagation>(0);
      c.services->offer(ImuPropagation::kName, propagation);
    };
    imu->on_consume = [this](const MeasurementData& m) { propagation->until_ = stampOf(m); };
    imu->on_emit = [this](WindowBatch& batch) {
      // A pose prior on every new keyframe at the propagated pose (keeps the problem posed).
      for (const KeyframeInfo& k : imu->context().graph->keyframes()) {
        if (k.id <= emitted) continue;
        batch.add(std::make_shared<AbsoluteFactor>(
            modality::kImu, k.id, state_names::navSpeedBias(k.id),
            Eigen::Map<const Eigen::VectorXd>(imu->context().states->find(
                                                  state_names::navSpeedBias(k.id)),
                                              9),
            0.1));
        emitted = k.id;
      }
    };
    gnss->on_consume = [this](const MeasurementData& m) {
      if (stampOf(m) == seconds(1.7)) throw std::runtime_error("receiver on fire");
      gnss->context().graph->requestNavState(stampOf(m), seconds(0.01));
    };
    run.sensors.push_back({PluginNode{"test_imu", "", YAML::Node(), "sensors.imu0", "imu0", std::nullopt}, imu});
    run.sensors.push_back(
        {PluginNode{"test_gnss", "", YAML::Node(), "sensors.gnss0", "gnss0", std::nullopt}, gnss});
  }
  RunAssembly run;
  std::shared_ptr<VectorSource> source;
  std::shared_ptr<HookSensor> imu;
  std::shared_ptr<HookSensor> gnss;
  std::shared_ptr<FakePropagation> propagation;
  KeyframeId emitted = kNoKeyframe;
};

TEST(EstimatorRun, RoutesSolvesAndWritesWithoutLeakingTruth) {
  const fs::path base = fs::temp_directory_path() / "vilog_graph_estimator_run";
  fs::remove_all(base);
  std::string trajectories[2];
  for (int with_truth = 0; with_truth < 2; ++with_truth) {
    const fs::path out = base / (with_truth ? "truth" : "plain");
    RunSetup s(out.string(), with_truth == 1);
    EstimatorRunOptions options;
    options.progress = false;
    EstimatorTotals totals;
    {
      EstimatorRun estimator(s.run, options);
      totals = estimator.execute();
    }
    EXPECT_EQ(s.imu->consumed, 301);
    EXPECT_EQ(s.gnss->consumed, 3);
    EXPECT_EQ(totals.measurements, 304);  // the ghost sensor's datum is not counted
    EXPECT_NEAR(totals.data_duration_s, 3.0, 1e-9);
    // Scheduled keyframes (0.5 s apart) and requested ones: 0, 0.5, 0.7 (GNSS), 1.2, 1.7 (the
    // fix there threw), 2.2, 2.7 (scheduled, the fix reuses it).
    EXPECT_EQ(totals.keyframes, 7);
    EXPECT_GE(totals.windows, 6);
    EXPECT_EQ(totals.topology, "I");
    for (const char* name : {"trajectory.tum", "trajectory_realtime.tum", "topology.csv",
                             "timing.csv", "calibration.csv", "config.yaml", "summary.json"}) {
      EXPECT_TRUE(fs::exists(out / name)) << name;
    }
    trajectories[with_truth] = readFile(out / "trajectory.tum");
    std::istringstream lines(trajectories[with_truth]);
    int poses = 0;
    for (std::string line; std::getline(lines, line);) {
      if (!line.empty() && line[0] != '#') ++poses;
    }
    EXPECT_EQ(poses, 7);  // the 4 marginalised keyframes, then the last window's 3
    const std::string topology = readFile(out / "topology.csv");
    EXPECT_NE(topology.find(",G"), std::string::npos) << topology;  // the failed window
    const std::string summary = readFile(out / "summary.json");
    if (with_truth) {
      EXPECT_EQ(summary.find("\"ate_m\": null"), std::string::npos) << summary;
    }
  }
  EXPECT_EQ(trajectories[0], trajectories[1]);
  fs::remove_all(base);
}

// A GNSS fix stamped at a scheduled keyframe's own time comes after the IMU sample that made the
// keyframe (equal stamps, source order). The window waits until the stream has moved past the
// stamp, so the fix's factor is in the window where its keyframe is the newest: that window's
// topology is IG. (Solved on the IMU sample, it was I, and the factor reached a later window.)
TEST(EstimatorRun, AMeasurementAtTheKeyframesOwnStampIsInItsWindow) {
  const fs::path out = fs::temp_directory_path() / "vilog_graph_estimator_run_tie";
  fs::remove_all(out);
  RunSetup s(out.string(), false);
  std::vector<KeyframeId> fix_keyframes;
  s.gnss->on_consume = [&](const MeasurementData& m) {
    const KeyframeId kf = s.gnss->context().graph->requestNavState(stampOf(m), seconds(0.01));
    if (kf != kNoKeyframe) fix_keyframes.push_back(kf);
  };
  s.gnss->on_emit = [&](WindowBatch& batch) {
    for (const KeyframeId kf : fix_keyframes) {
      batch.add(std::make_shared<AbsoluteFactor>(
          modality::kGnss, kf, state_names::navSpeedBias(kf),
          Eigen::Map<const Eigen::VectorXd>(
              s.gnss->context().states->find(state_names::navSpeedBias(kf)), 9),
          1.0));
    }
    fix_keyframes.clear();
  };
  EstimatorRunOptions options;
  options.progress = false;
  {
    EstimatorRun estimator(s.run, options);
    estimator.execute();
  }
  // Keyframes 0, 0.5, 0.7 (made by the fix's request), 1.2, 1.7, 2.2, 2.7 (1.7 and 2.7
  // scheduled on the IMU sample, then reused by the fix): the windows whose newest keyframe
  // carries a fix.
  const std::string topology = readFile(out / "topology.csv");
  for (const char* stamp : {"0.700000000", "1.700000000", "2.700000000"}) {
    // Row "window,newest_stamp,topology,...": the field after the stamp.
    const std::string key = std::string(",") + stamp + ",";
    const std::size_t row = topology.find(key);
    ASSERT_NE(row, std::string::npos) << stamp << "\n" << topology;
    const std::size_t begin = row + key.size();
    EXPECT_EQ(topology.substr(begin, topology.find(',', begin) - begin), "IG")
        << stamp << "\n" << topology;
  }
  fs::remove_all(out);
}

// sensors.<name>.stamp_shift_s: the plugin receives exactly stamp + shift, the others their
// stamps unchanged, and the stream the plugins see stays in stamp order.
TEST(EstimatorRun, StampShiftMovesExactlyThatSensorsStampsAndKeepsOrder) {
  const fs::path out = fs::temp_directory_path() / "vilog_graph_estimator_run_shift";
  fs::remove_all(out);
  RunSetup s(out.string(), false);
  s.run.sensors[1].node.stamp_shift_s = -0.0173;  // gnss0
  std::vector<std::pair<std::string, Timestamp>> seen;
  const auto imu_consume = s.imu->on_consume;
  s.imu->on_consume = [&](const MeasurementData& m) {
    seen.emplace_back("imu0", stampOf(m));
    imu_consume(m);
  };
  s.gnss->on_consume = [&](const MeasurementData& m) { seen.emplace_back("gnss0", stampOf(m)); };
  EstimatorRunOptions options;
  options.progress = false;
  {
    EstimatorRun estimator(s.run, options);
    estimator.execute();
  }
  std::vector<Timestamp> imu, gnss;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    if (i > 0) {
      ASSERT_LE(seen[i - 1].second, seen[i].second) << i;
    }
    (seen[i].first == "imu0" ? imu : gnss).push_back(seen[i].second);
  }
  std::vector<Timestamp> imu_source, gnss_source;
  for (const Measurement& m : s.source->data) {
    if (m.sensor == "imu0") imu_source.push_back(stampOf(m.data));
    if (m.sensor == "gnss0") gnss_source.push_back(stampOf(m.data) - 17300000);
  }
  EXPECT_EQ(imu, imu_source);
  EXPECT_EQ(gnss, gnss_source);
  EXPECT_EQ(gnss.size(), 3u);
  fs::remove_all(out);
}

}  // namespace
}  // namespace vilog::kernel::test
