// The gnss plugin on the simulator's own GNSS stream (`vilog sim`, urban, 90 s, noise and
// multipath outliers on): the conventions of both sides (lever arm, geodetic origin, fix phase,
// covariance) agree. Keyframes come from the ground truth seen in a frame of known yaw.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "gnss_fakes.h"
#include "gnss_plugin.h"
#include "vilog/dataset/folder_reader.h"
#include "vilog/parameters.h"

namespace vilog::gnss {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Ground truth T_w_b at t, linear in p and slerp in q between the samples around t.
Pose truthAt(const std::vector<GroundTruthPose>& truth, Timestamp t) {
  auto it = std::lower_bound(truth.begin(), truth.end(), t,
                             [](const GroundTruthPose& g, Timestamp s) { return g.stamp < s; });
  if (it == truth.begin()) return it->T_w_b;
  if (it == truth.end()) return truth.back().T_w_b;
  const GroundTruthPose& b = *it;
  const GroundTruthPose& a = *(it - 1);
  const double s = static_cast<double>(t - a.stamp) / static_cast<double>(b.stamp - a.stamp);
  return Pose((1 - s) * a.T_w_b.p + s * b.T_w_b.p, a.T_w_b.q.slerp(s, b.T_w_b.q));
}

TEST(GnssSimData, AlignsAndWhitensTheSimulatorsFixes) {
  const std::filesystem::path out =
      std::filesystem::path(VILOG_BINARY_DIR) / "tests" / "gnss" / "sim_urban_90s";
  std::filesystem::remove_all(out);
  const std::string command = std::string("\"") + VILOG_EXECUTABLE + "\" sim \"" +
                              VILOG_SOURCE_DIR + "/configs/sim/urban.yaml\" --out \"" +
                              out.string() +
                              "\" --set source.duration_s=90 --set sensors.lidar0=null"
                              " --set sensors.cam0=null > /dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;

  dataset::FolderReader reader;
  reader.open(out.string());
  ASSERT_TRUE(reader.hasGroundTruth());
  reader.select({"gnss0"});
  const std::vector<GroundTruthPose>& truth = reader.groundTruth();
  std::set<Timestamp> outliers;
  {
    std::ifstream file(out / "gnss_outliers.csv");
    std::string line;
    while (std::getline(file, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::stringstream fields(line);
      std::string sensor, stamp;
      std::getline(fields, sensor, ',');
      std::getline(fields, stamp, ',');
      outliers.insert(std::stoll(stamp));
    }
  }
  const YAML::Node origin = YAML::LoadFile((out / "truth.yaml").string())["origin"];

  // The estimator's frame: yaw −73° and an offset from ENU.
  const Pose T_enu_old(
      Eigen::Vector3d(-40.0, 25.0, 1.0),
      Eigen::Quaterniond(Eigen::AngleAxisd(73.0 * kPi / 180.0, Eigen::Vector3d::UnitZ())));
  kernel::StateRegistryImpl registry;
  testing::FakeGraph graph(registry);
  graph.pose_at = [&](Timestamp t) { return T_enu_old.inverse() * truthAt(truth, t); };
  testing::CapturingLogger log;
  GnssPlugin plugin;
  YAML::Node params;
  params["origin"] = origin;
  // The keyframes here come from the ground truth (no dead-reckoning drift), so the tight gate
  // that rejects the 17 m multipath fix at alignment time applies; the plugin's default (3 m)
  // is sized for the drift of a real IMU-only start, where it lets such a fix through.
  params["heading_max_rms_m"] = 1.0;
  params = validateParameters(params, plugin.parameters(), "sensors.gnss0");
  plugin.configure(params, PluginContext{"gnss0", "sensors.gnss0", "", &log});
  plugin.initialize(SensorContext{"gnss0", &registry, &graph, nullptr, &log});

  // Each new factor is evaluated right after emit(), while its keyframe is in the window:
  // whitened residuals at the (re-expressed) truth are χ²(3) for the clean fixes and large for
  // the multipath ones.
  testing::FakeBatch batch;
  std::size_t evaluated = 0;
  double sum = 0.0;
  int clean = 0, outliers_seen = 0;
  Measurement m;
  int fixes = 0;
  while (reader.next(m)) {
    plugin.consume(m.data);
    plugin.emit(batch);
    for (; evaluated < batch.factors.size(); ++evaluated) {
      const Factor& factor = *batch.factors[evaluated];
      const double* values[] = {registry.find(factor.blocks()[0])};
      ASSERT_NE(values[0], nullptr);
      Eigen::Vector3d e;
      ASSERT_TRUE(factor.evaluate(values, e.data(), nullptr));
      ASSERT_TRUE(graph.keyframe(factor.keyframe()).has_value());
      if (outliers.count(graph.keyframe(factor.keyframe())->stamp) != 0) {
        ++outliers_seen;
        EXPECT_GT(e.squaredNorm(), 100.0);
      } else {
        sum += e.squaredNorm();
        ++clean;
      }
    }
    while (graph.keyframes().size() > 20) graph.marginalizeOldest(plugin);
    ++fixes;
  }
  ASSERT_GE(fixes, 85);
  ASSERT_TRUE(plugin.headingAligned());
  ASSERT_EQ(graph.transforms.size(), 1u);
  const Pose& T = graph.transforms[0];
  // 5 cm noise over a >= 20 m track: the yaw within a few tenths of a degree, the origin
  // (configured as the simulator's) within decimetres.
  EXPECT_LT(T.q.angularDistance(T_enu_old.q), 0.3 * kPi / 180.0);
  EXPECT_LT((T.p - T_enu_old.p).head<2>().norm(), 0.5);
  EXPECT_LT(std::abs(T.p.z() - T_enu_old.p.z()), 0.1);

  ASSERT_GE(clean, 20);
  // The transform's own error (a few cm) inflates D slightly above 3.
  EXPECT_GT(sum / clean, 1.5);
  EXPECT_LT(sum / clean, 6.0);
  std::cout << "sim data: " << fixes << " fixes, " << batch.factors.size() << " factors ("
            << outliers_seen << " multipath), mean D " << sum / clean << ", yaw error "
            << T.q.angularDistance(T_enu_old.q) * 180.0 / kPi << " deg, " << plugin.report().size()
            << " report values\n";
  for (const auto& message : log.messages) {
    if (message.second.find("heading aligned") != std::string::npos) {
      std::cout << message.second << "\n";
    }
  }
  // The first fix of this data set is a multipath outlier (17 m): the alignment's retry
  // drops it (it is in the pairs recorded when its keyframe left the window).
  ASSERT_FALSE(outliers.empty());
  EXPECT_NE(log.messages.end(),
            std::find_if(log.messages.begin(), log.messages.end(), [](const auto& message) {
              return message.second.find("1 rejected") != std::string::npos;
            }));
}

}  // namespace
}  // namespace vilog::gnss
