// The stage that applies sensors.<name>.stamp_shift_s between the source and the plugins: each
// shifted sensor's stamps move by exactly its shift, the others not at all, and the merged
// stream comes out in non-decreasing stamp order, ties in source order.
#include "pipeline/stamp_shift.h"

#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace vilog::kernel {
namespace {

Timestamp ms(double v) { return fromSeconds(v * 1e-3); }

// A source-ordered stream: IMU at 200 Hz, camera at 10 Hz, LiDAR at 10 Hz (phase 3 ms), GNSS at
// 1 Hz, 3 s; each measurement tagged by its index so that it can be followed through the stage.
std::vector<Measurement> stream() {
  std::vector<Measurement> out;
  for (int k = 0; k <= 600; ++k) {
    const Timestamp t = ms(5.0 * k);
    out.push_back({"imu0", ImuSample{t, Eigen::Vector3d::Constant(k), Eigen::Vector3d::Zero()}});
    if (k % 20 == 0) out.push_back({"cam0", FeatureFrame{t, k, 0, {}}});
    if (k % 20 == 1) out.push_back({"lidar0", PointCloud{t - ms(2.0), {LidarPoint{}}}});
    if (k % 200 == 74) out.push_back({"gnss0", GnssFix{t}});
  }
  return out;
}

std::vector<Measurement> run(StampShifter& shifter, const std::vector<Measurement>& in) {
  std::vector<Measurement> out;
  Measurement m;
  for (const Measurement& x : in) {
    shifter.push(x);
    while (shifter.pop(m)) out.push_back(m);
  }
  shifter.finish();
  while (shifter.pop(m)) out.push_back(m);
  return out;
}

TEST(StampShift, MovesExactlyTheShiftedSensorsAndKeepsTheStreamOrdered) {
  const std::map<std::string, Timestamp> shifts{
      {"lidar0", ms(17.0)}, {"cam0", ms(-12.0)}, {"gnss0", ms(-5.0)}};
  StampShifter shifter(shifts);
  ASSERT_TRUE(shifter.active());
  const std::vector<Measurement> in = stream();
  const std::vector<Measurement> out = run(shifter, in);
  ASSERT_EQ(out.size(), in.size());
  EXPECT_EQ(shifter.buffered(), 0u);
  for (std::size_t i = 1; i < out.size(); ++i) {
    ASSERT_LE(stampOf(out[i - 1].data), stampOf(out[i].data)) << i;
  }
  // Every input comes out once with stamp + its sensor's shift: match by sensor and occurrence.
  std::map<std::string, std::vector<Timestamp>> before, after;
  for (const Measurement& m : in) before[m.sensor].push_back(stampOf(m.data));
  for (const Measurement& m : out) after[m.sensor].push_back(stampOf(m.data));
  for (const auto& [sensor, stamps] : before) {
    const auto it = shifts.find(sensor);
    const Timestamp shift = it == shifts.end() ? 0 : it->second;
    ASSERT_EQ(after[sensor].size(), stamps.size()) << sensor;
    for (std::size_t k = 0; k < stamps.size(); ++k) {
      ASSERT_EQ(after[sensor][k], stamps[k] + shift) << sensor << " #" << k;
    }
  }
  // The payload travels with its stamp (the camera frame's width carries its IMU index).
  for (const Measurement& m : out) {
    if (const auto* f = std::get_if<FeatureFrame>(&m.data)) {
      EXPECT_EQ(f->stamp, ms(5.0 * f->width) - ms(12.0));
    }
  }
}

TEST(StampShift, TiesKeepSourceOrderAndNothingWaitsLongerThanTheShiftSpread) {
  // The camera shifted by +5 ms lands exactly on the next IMU sample: the camera (earlier from
  // the source) goes first. Nothing is held once the source has moved past its stamp.
  StampShifter shifter({{"cam0", ms(5.0)}});
  std::vector<Measurement> out;
  Measurement m;
  shifter.push({"imu0", ImuSample{ms(0.0)}});
  FeatureFrame frame;
  frame.stamp = ms(0.0);
  shifter.push({"cam0", frame});
  while (shifter.pop(m)) out.push_back(m);
  EXPECT_EQ(out.size(), 1u) << "the IMU sample at 0 cannot be overtaken: min shift is 0";
  // The camera frame, now at 5 ms, can be overtaken until the source reaches 5 ms.
  EXPECT_EQ(shifter.buffered(), 1u);
  shifter.push({"imu0", ImuSample{ms(5.0)}});
  while (shifter.pop(m)) out.push_back(m);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[1].sensor, "cam0");
  EXPECT_EQ(out[2].sensor, "imu0");
  EXPECT_EQ(stampOf(out[1].data), stampOf(out[2].data));
}

TEST(StampShift, NoShiftIsNoStage) {
  EXPECT_FALSE(StampShifter({}).active());
  EXPECT_FALSE(StampShifter({{"cam0", 0}}).active());
}

}  // namespace
}  // namespace vilog::kernel
