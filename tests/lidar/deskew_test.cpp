// deskewSweep (eq. 9–10) against the simulator's truth on `mav` during its fastest yaw turn
// (configs/sim/mav.yaml's suite, true extrinsic and time offset, noise off): every point within
// 30 m lands within 1 cm of where the truth puts it in l at the sweep's start, both with the
// truth as the propagation (the math) and through the IMU plugin's propagation (ImuPropagator
// fed the simulated readings); without de-skew the same points are off by far more. Also: the
// sweep is refused until coveredUntil() reaches its end, the column poses come from one
// navStatesAt() call, point order does not matter, and a refused stamp is reported.
#include "sweep_deskew.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "imu_propagator.h"
#include "sim_source.h"
#include "truth_propagation.h"
#include "vilog/pose.h"
#include "vilog/time.h"

namespace vilog::lidar {
namespace {

using sim::SimSource;
using sim::Trajectory;

constexpr double kRangeLimitM = 30.0;
constexpr double kRequiredErrorM = 0.01;  // issue 11: < 1 cm

const YAML::Node& mavSource() {
  static const YAML::Node source = YAML::LoadFile(std::string(VILOG_SOURCE_DIR) + "/configs/sim/mav.yaml")["source"];
  return source;
}

Pose truthPose(const YAML::Node& node) {
  const auto rows = node["matrix"].as<std::vector<std::vector<double>>>();
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) T(r, c) = rows[r][c];
  }
  return Pose::fromMatrix(T);
}

using test::TruthPropagation;

// The fastest yaw turn of `mav` (seed 1), one sweep across its peak, and the IMU readings up to
// just after the sweep: generated once for all tests (the LiDAR is ray-cast for that sweep only,
// every other one falls in a `loss` interval).
class MavYawTurn : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    YAML::Node params = YAML::Clone(mavSource());
    params["noise"] = false;
    const YAML::Node truth = params["truth"]["lidar0"];
    T_b_l_ = new Pose(truthPose(truth["T_b_l"]));
    dt_s_ = truth["dt_s"].as<double>();
    const double rate_hz = truth["rate_hz"].as<double>();

    // The turn: the largest |ω_z| of the truth (b is front-right-down, so ω_z is the yaw rate
    // while nearly level), then the sweep with the peak in its middle.
    auto scout = open(params, {{"imu0", "imu"}});
    const Trajectory& traj0 = scout->scenario().trajectory;
    double best = 0.0;
    for (double t = traj0.startTime() + 1.0; t < traj0.endTime() - 1.0; t += 0.005) {
      const double w = std::fabs(traj0.at(t).omega_b.z());
      if (w > best) {
        best = w;
        peak_t_ = t;
      }
    }
    peak_rate_ = best;
    const long long k = std::llround((peak_t_ - dt_s_) * rate_hz - 0.5);
    const double t_start = static_cast<double>(k) / rate_hz + dt_s_;
    YAML::Node lidar = params["lidar"];
    YAML::Node loss(YAML::NodeType::Sequence);
    loss.push_back(std::vector<double>{0.0, t_start - 0.05});
    loss.push_back(std::vector<double>{t_start + 1.0 / rate_hz + 0.05, 1e6});
    lidar["loss"] = loss;
    params["lidar"] = lidar;

    source_ = open(params, {{"imu0", "imu"}, {"lidar0", "lidar"}}).release();
    start_ns_ = fromSeconds(1700000000.0);
    sweep_ = new PointCloud();
    imu_ = new std::vector<ImuSample>();
    Measurement m;
    Timestamp stop = kTimestampMax;
    while (source_->next(m)) {
      if (std::holds_alternative<PointCloud>(m.data)) {
        *sweep_ = std::get<PointCloud>(m.data);
        stop = sweep_->stamp + fromSeconds(dt_s_ + 0.15);
      } else if (std::holds_alternative<ImuSample>(m.data)) {
        imu_->push_back(std::get<ImuSample>(m.data));
        if (imu_->back().stamp > stop) break;
      }
    }
  }
  static void TearDownTestSuite() {
    delete source_;
    delete sweep_;
    delete imu_;
    delete T_b_l_;
  }

  static std::unique_ptr<SimSource> open(const YAML::Node& params,
                                         const std::vector<std::pair<std::string, std::string>>& sensors) {
    auto source = std::make_unique<SimSource>();
    source->configure(params, PluginContext{"source", "source", "", nullptr});
    SourceContext context;
    for (const auto& [name, plugin] : sensors) context.sensors.push_back(SensorRequest{name, plugin, "", YAML::Node()});
    source->open(context);
    return source;
  }

  const Trajectory& trajectory() const { return source_->scenario().trajectory; }

  // The truth of point i in l at the sweep's true start.
  Eigen::Vector3d truthAtStart(const LidarPoint& p) const {
    const double t0 = toSeconds(sweep_->stamp - start_ns_) + dt_s_;
    const Pose T_w_lk = trajectory().poseAt(t0) * *T_b_l_;
    const Pose T_w_l = trajectory().poseAt(t0 + static_cast<double>(p.time_offset_s)) * *T_b_l_;
    return T_w_lk.inverse() * (T_w_l * Eigen::Vector3d(p.x, p.y, p.z));
  }

  struct Errors {
    double max_deskewed = 0.0;
    double max_raw = 0.0;
    int points = 0;
  };
  // Over the points within 30 m: the largest distance to the truth after and before de-skew.
  Errors errorsOf(const PointCloud& deskewed) const {
    Errors e;
    EXPECT_EQ(deskewed.points.size(), sweep_->points.size());
    for (std::size_t i = 0; i < sweep_->points.size(); ++i) {
      const LidarPoint& raw = sweep_->points[i];
      const Eigen::Vector3d p_raw(raw.x, raw.y, raw.z);
      if (p_raw.norm() > kRangeLimitM) continue;
      const Eigen::Vector3d truth = truthAtStart(raw);
      const LidarPoint& d = deskewed.points[i];
      e.max_deskewed = std::max(e.max_deskewed, (Eigen::Vector3d(d.x, d.y, d.z) - truth).norm());
      e.max_raw = std::max(e.max_raw, (p_raw - truth).norm());
      ++e.points;
    }
    return e;
  }

  static SimSource* source_;
  static PointCloud* sweep_;
  static std::vector<ImuSample>* imu_;
  static Pose* T_b_l_;
  static double dt_s_;
  static double peak_t_;
  static double peak_rate_;
  static Timestamp start_ns_;
};

SimSource* MavYawTurn::source_ = nullptr;
PointCloud* MavYawTurn::sweep_ = nullptr;
std::vector<ImuSample>* MavYawTurn::imu_ = nullptr;
Pose* MavYawTurn::T_b_l_ = nullptr;
double MavYawTurn::dt_s_ = 0.0;
double MavYawTurn::peak_t_ = 0.0;
double MavYawTurn::peak_rate_ = 0.0;
Timestamp MavYawTurn::start_ns_ = 0;

TEST_F(MavYawTurn, TheSweepIsAFastTurn) {
  ASSERT_GT(sweep_->points.size(), 1000u);
  // mav's yaw turns reach 280°/s (issue 11): a gentle sweep would not test the de-skew.
  EXPECT_GT(peak_rate_ * 180.0 / M_PI, 200.0) << "peak yaw rate at t = " << peak_t_ << " s";
  std::cout << "[ info ] sweep at " << toSeconds(sweep_->stamp - start_ns_) << " s (LiDAR clock), peak yaw rate "
            << peak_rate_ * 180.0 / M_PI << " deg/s, " << sweep_->points.size() << " points\n";
}

TEST_F(MavYawTurn, DeskewWithTheTruthPropagationIsExact) {
  TruthPropagation truth(trajectory(), start_ns_);
  const DeskewResult result = deskewSweep(*sweep_, truth, *T_b_l_, dt_s_);
  ASSERT_EQ(result.status, DeskewStatus::kDone) << result.message;
  EXPECT_EQ(truth.calls_, 1) << "one navStatesAt() call for all the columns";
  EXPECT_EQ(result.columns, 1024u) << "16 rings fire at once: one stamp a column, t_k the first";
  EXPECT_EQ(result.start, sweep_->stamp + fromSeconds(dt_s_));
  EXPECT_EQ(result.invalid_points, 0u);
  const Errors e = errorsOf(result.cloud);
  ASSERT_GT(e.points, 1000);
  EXPECT_LT(e.max_deskewed, kRequiredErrorM);
  EXPECT_GT(e.max_raw, 10 * kRequiredErrorM) << "without de-skew the test could not fail";
  std::cout << "[ info ] truth propagation: " << e.points << " points within 30 m, max error "
            << e.max_deskewed * 1e3 << " mm de-skewed, " << e.max_raw * 1e3 << " mm raw\n";
}

TEST_F(MavYawTurn, DeskewThroughTheImuPluginPropagation) {
  imu::ImuPropagator propagator;
  // The initial state at the truth of the last reading at or before the sweep's start (the
  // readings are noise-free, the biases zero).
  const Timestamp t_k = sweep_->stamp + fromSeconds(dt_s_);
  const auto first = std::find_if(imu_->begin(), imu_->end(), [&](const ImuSample& s) { return s.stamp > t_k; });
  ASSERT_NE(first, imu_->begin());
  const ImuSample& anchor = *(first - 1);
  const sim::KinematicState x0 = trajectory().at(toSeconds(anchor.stamp - start_ns_));
  imu::NavState s0;
  s0.p_w_b = x0.p_w_b;
  s0.q_w_b = Eigen::Quaterniond(x0.R_w_b).normalized();
  s0.v_w = x0.v_w_b;
  propagator.setInitialState(anchor.stamp, s0);

  // Readings up to the middle of the sweep: not ready.
  const Timestamp middle = t_k + fromSeconds(0.05);
  std::size_t next = 0;
  for (; next < imu_->size() && (*imu_)[next].stamp <= middle; ++next) propagator.buffer().push((*imu_)[next]);
  DeskewResult result = deskewSweep(*sweep_, propagator, *T_b_l_, dt_s_);
  EXPECT_EQ(result.status, DeskewStatus::kNotReady);
  EXPECT_NE(result.message.find("lidar sweep at stamp"), std::string::npos) << result.message;
  EXPECT_LT(propagator.coveredUntil(), result.end);
  // The rest: done.
  for (; next < imu_->size(); ++next) propagator.buffer().push((*imu_)[next]);
  ASSERT_GE(propagator.coveredUntil(), result.end);
  result = deskewSweep(*sweep_, propagator, *T_b_l_, dt_s_);
  ASSERT_EQ(result.status, DeskewStatus::kDone) << result.message;
  const Errors e = errorsOf(result.cloud);
  ASSERT_GT(e.points, 1000);
  EXPECT_LT(e.max_deskewed, kRequiredErrorM);
  EXPECT_GT(e.max_raw, 10 * kRequiredErrorM);
  std::cout << "[ info ] IMU plugin propagation: " << e.points << " points within 30 m, max error "
            << e.max_deskewed * 1e3 << " mm de-skewed, " << e.max_raw * 1e3 << " mm raw\n";
}

// The extrinsic enters the de-skew (the motion of l is b's conjugated by T_b_l): 2° off about
// b's x axis, the residual distortion of the points within 30 m is well above the 1 cm bound, so
// the plugin re-de-skews with the current estimate when it re-associates.
TEST_F(MavYawTurn, AWrongExtrinsicLeavesDistortion) {
  TruthPropagation truth(trajectory(), start_ns_);
  const Pose T_b_l_off(T_b_l_->p, Eigen::Quaterniond(Eigen::AngleAxisd(2.0 * M_PI / 180.0, Eigen::Vector3d::UnitX())) * T_b_l_->q);
  const DeskewResult result = deskewSweep(*sweep_, truth, T_b_l_off, dt_s_);
  ASSERT_EQ(result.status, DeskewStatus::kDone);
  double max_per_metre = 0.0;
  for (std::size_t i = 0; i < sweep_->points.size(); ++i) {
    const LidarPoint& raw = sweep_->points[i];
    const double range = Eigen::Vector3d(raw.x, raw.y, raw.z).norm();
    if (range > kRangeLimitM || range < 1.0) continue;
    const LidarPoint& d = result.cloud.points[i];
    const double error = (Eigen::Vector3d(d.x, d.y, d.z) - truthAtStart(raw)).norm();
    max_per_metre = std::max(max_per_metre, error / range);
  }
  EXPECT_GT(max_per_metre * kRangeLimitM, kRequiredErrorM);
  std::cout << "[ info ] extrinsic 2 deg off: residual distortion up to " << max_per_metre * 1e3 << " mm per metre\n";
}

// Re-de-skewing (what the plugin does to a frame's plane points once T_b_l has moved): the
// sweep de-skewed with the 2°-off extrinsic, its points taken again through redeskewPoint with
// each point's column motion and the true extrinsic, are the sweep de-skewed with the true one,
// and within the 1 cm of the truth.
TEST_F(MavYawTurn, ReDeskewingWithTheNewExtrinsicIsDeskewingWithIt) {
  TruthPropagation truth(trajectory(), start_ns_);
  const Pose T_b_l_off(T_b_l_->p, Eigen::Quaterniond(Eigen::AngleAxisd(2.0 * M_PI / 180.0, Eigen::Vector3d::UnitX())) * T_b_l_->q);
  const DeskewResult off = deskewSweep(*sweep_, truth, T_b_l_off, dt_s_);
  const DeskewResult right = deskewSweep(*sweep_, truth, *T_b_l_, dt_s_);
  ASSERT_EQ(off.status, DeskewStatus::kDone);
  ASSERT_EQ(right.status, DeskewStatus::kDone);
  ASSERT_EQ(off.column_of_point.size(), sweep_->points.size());
  ASSERT_EQ(off.T_bk_b.size(), off.columns);
  double worst_vs_deskew = 0.0, worst_vs_truth = 0.0;
  int checked = 0;
  for (std::size_t i = 0; i < sweep_->points.size(); ++i) {
    const LidarPoint& raw = sweep_->points[i];
    const Eigen::Vector3d p_raw(raw.x, raw.y, raw.z);
    const double range = p_raw.norm();
    if (range > kRangeLimitM || range < 1.0 || off.column_of_point[i] == kNoColumn) continue;
    const Eigen::Vector3d again = redeskewPoint(p_raw, off.T_bk_b[off.column_of_point[i]], *T_b_l_);
    const LidarPoint& d = right.cloud.points[i];
    worst_vs_deskew = std::max(worst_vs_deskew, (again - Eigen::Vector3d(d.x, d.y, d.z)).norm());
    worst_vs_truth = std::max(worst_vs_truth, (again - truthAtStart(raw)).norm());
    ++checked;
  }
  ASSERT_GT(checked, 1000);
  EXPECT_LT(worst_vs_deskew, 1e-5);  // float storage of the de-skewed cloud
  EXPECT_LT(worst_vs_truth, kRequiredErrorM);
}

TEST_F(MavYawTurn, NotReadyUntilCoveredAndRefusedStampsReported) {
  TruthPropagation truth(trajectory(), start_ns_);
  const SweepSpan span = sweepSpan(*sweep_, dt_s_);
  // The last column fires 1023/1024 of a sweep after the start (float offsets: a few ns).
  EXPECT_NEAR(static_cast<double>(span.end - span.start), 0.1 * 1023.0 / 1024.0 * 1e9, 10.0);
  truth.covered_ = span.end - 1;
  DeskewResult result = deskewSweep(*sweep_, truth, *T_b_l_, dt_s_);
  EXPECT_EQ(result.status, DeskewStatus::kNotReady);
  EXPECT_EQ(truth.calls_, 0) << "nothing asked before the sweep is covered";
  truth.covered_ = span.end;
  truth.refuse_before_ = span.start + 1;  // e.g. the initial state after the sweep's start
  result = deskewSweep(*sweep_, truth, *T_b_l_, dt_s_);
  EXPECT_EQ(result.status, DeskewStatus::kNoPropagation);
  EXPECT_NE(result.message.find("refused the point time"), std::string::npos) << result.message;
  truth.refuse_before_ = kTimestampMin;
  result = deskewSweep(*sweep_, truth, *T_b_l_, dt_s_);
  EXPECT_EQ(result.status, DeskewStatus::kDone);
}

TEST_F(MavYawTurn, PointOrderDoesNotMatterAndBadTimesAreMarked) {
  TruthPropagation truth(trajectory(), start_ns_);
  const DeskewResult sorted = deskewSweep(*sweep_, truth, *T_b_l_, dt_s_);
  ASSERT_EQ(sorted.status, DeskewStatus::kDone);
  // Shuffled, with one point's time not finite.
  PointCloud shuffled = *sweep_;
  std::vector<std::size_t> perm(shuffled.points.size());
  for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
  std::shuffle(perm.begin(), perm.end(), std::mt19937_64(3));
  for (std::size_t i = 0; i < perm.size(); ++i) shuffled.points[i] = sweep_->points[perm[i]];
  shuffled.points[5].time_offset_s = std::nanf("");
  const DeskewResult result = deskewSweep(shuffled, truth, *T_b_l_, dt_s_);
  ASSERT_EQ(result.status, DeskewStatus::kDone);
  EXPECT_EQ(result.invalid_points, 1u);
  EXPECT_TRUE(std::isnan(result.cloud.points[5].x));
  for (std::size_t i = 0; i < perm.size(); ++i) {
    if (i == 5) continue;
    const LidarPoint& a = result.cloud.points[i];
    const LidarPoint& b = sorted.cloud.points[perm[i]];
    ASSERT_EQ(a.x, b.x);
    ASSERT_EQ(a.y, b.y);
    ASSERT_EQ(a.z, b.z);
    ASSERT_EQ(a.ring, b.ring);
  }
  // A non-finite offset or extrinsic is refused, naming the sweep.
  EXPECT_THROW(deskewSweep(*sweep_, truth, *T_b_l_, std::nan("")), std::invalid_argument);
  Pose broken = *T_b_l_;
  broken.p.x() = INFINITY;
  EXPECT_THROW(deskewSweep(*sweep_, truth, broken, dt_s_), std::invalid_argument);
  // An empty sweep is de-skewed to nothing.
  PointCloud empty;
  empty.stamp = sweep_->stamp;
  const DeskewResult none = deskewSweep(empty, truth, *T_b_l_, dt_s_);
  EXPECT_EQ(none.status, DeskewStatus::kDone);
  EXPECT_TRUE(none.cloud.points.empty());
}

}  // namespace
}  // namespace vilog::lidar
