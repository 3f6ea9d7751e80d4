// Trajectory file readers and the TUM writer: formats, exact stamps, error messages.
#include "eval/trajectory.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "vilog/errors.h"

namespace vilog::eval {
namespace {

const std::string kDataDir = std::string(VILOG_SHARED_DATA_DIR) + "/evo_testdata";

/// The message of the InputError `f` throws (fails the test if it throws nothing or else).
template <typename F>
std::string inputErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected vilog::InputError, got: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected vilog::InputError, nothing was thrown";
  return {};
}

Trajectory tum(const std::string& text) {
  std::istringstream in(text);
  return readTumTrajectory(in, "est.txt");
}

TEST(TumReader, SkipsCommentsAndBlankLinesAndReadsAnyNotation) {
  const Trajectory t = tum(
      "# timestamp tx ty tz qx qy qz qw\n"
      "\n"
      "1403715529.112143517 1 2 3 0 0 0 1\n"
      "   \t\n"
      "  # indented comment\n"
      "1.403715529212142944e+09\t-6.151e-02 4.838E-2 +0.17712 0 0 0.7071067811865476 "
      "0.7071067811865476\r\n"
      "1403715530 0 0 0 0 0 0 2\n");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].t, 1403715529112143517);
  EXPECT_EQ(t[1].t, 1403715529212142944);  // exact, not through a double
  EXPECT_EQ(t[2].t, 1403715530000000000);
  EXPECT_EQ(t[0].T_w_b.p, Eigen::Vector3d(1, 2, 3));
  EXPECT_DOUBLE_EQ(t[1].T_w_b.p.x(), -0.06151);
  EXPECT_DOUBLE_EQ(t[1].T_w_b.p.y(), 0.04838);
  EXPECT_DOUBLE_EQ(t[1].T_w_b.q.z(), 0.7071067811865476);
  // A quaternion that is not unit is normalised (evo's quaternion_matrix does the same).
  EXPECT_DOUBLE_EQ(t[2].T_w_b.q.w(), 1.0);
  EXPECT_DOUBLE_EQ(t[2].T_w_b.q.norm(), 1.0);
}

TEST(TumReader, QuaternionIsXyzwOnTheLine) {
  const Trajectory t = tum("0 0 0 0 0.1 0.2 0.3 0.9\n");
  const Eigen::Quaterniond q = Eigen::Quaterniond(0.9, 0.1, 0.2, 0.3).normalized();
  EXPECT_TRUE(t[0].T_w_b.q.isApprox(q, 1e-15));
}

TEST(TumReader, KeepsEqualStampsAsEvoDoes) {
  const Trajectory t = tum("1.5 0 0 0 0 0 0 1\n1.5 1 0 0 0 0 0 1\n1.6 2 0 0 0 0 0 1\n");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].t, t[1].t);
}

TEST(TumReader, ReadsTheEvoTestFiles) {
  // V102.txt is written in exponent notation throughout.
  const Trajectory v102 = readTumTrajectory(kDataDir + "/V102.txt");
  ASSERT_EQ(v102.size(), 807u);
  EXPECT_EQ(v102.front().t, 1403715529112143517);
  EXPECT_DOUBLE_EQ(v102.front().T_w_b.p.x(), -6.151000000000000217e-02);
  const Trajectory gt = readTumTrajectory(kDataDir + "/freiburg1_xyz-groundtruth.txt");
  ASSERT_EQ(gt.size(), 3000u);
  EXPECT_EQ(gt.front().t, 1305031098665900000);
  // Large UTM-like coordinates keep their digits.
  const Trajectory geo = readTumTrajectory(kDataDir + "/georeferenced.tum");
  ASSERT_EQ(geo.size(), 1000u);
  EXPECT_EQ(geo.front().t, 1706282470098386526);
  EXPECT_DOUBLE_EQ(geo.front().T_w_b.p.y(), 5.429380172093272209e+06);
}

TEST(TumReader, ErrorsNameFileAndLine) {
  EXPECT_EQ(inputErrorOf([] { tum("# header\n0 0 0 0 0 0 0 1\n1 0 0 0 0 0 1\n"); }),
            "est.txt:3: expected 8 numbers 't x y z qx qy qz qw', found 7");
  EXPECT_EQ(inputErrorOf([] { tum("0 0 0 nan 0 0 0 1\n"); }),
            "est.txt:1: field 4 ('nan') is not a finite number");
  EXPECT_EQ(inputErrorOf([] { tum("0 0 0 inf 0 0 0 1\n"); }),
            "est.txt:1: field 4 ('inf') is not a finite number");
  EXPECT_EQ(inputErrorOf([] { tum("0 0 0 1,5 0 0 0 1\n"); }),
            "est.txt:1: field 4 ('1,5') is not a number");
  EXPECT_EQ(inputErrorOf([] { tum("\n\n12:00 0 0 0 0 0 0 1\n"); }),
            "est.txt:3: field 1 ('12:00') is not a time stamp in seconds");
  EXPECT_EQ(inputErrorOf([] { tum("0 0 0 0 0 0 0 0\n"); }), "est.txt:1: the quaternion is zero");
  EXPECT_EQ(inputErrorOf([] { tum("2 0 0 0 0 0 0 1\n\n1 0 0 0 0 0 0 1\n"); }),
            "est.txt:3: stamp 1.000000000 s goes back in time (line 1 has 2.000000000 s)");
  EXPECT_EQ(inputErrorOf([] { tum("# only a comment\n"); }), "est.txt: no poses in the file");
  const std::string missing = inputErrorOf([] { readTumTrajectory("/nonexistent/est.txt"); });
  EXPECT_NE(missing.find("/nonexistent/est.txt"), std::string::npos) << missing;
}

TEST(EurocReader, ReadsStateGroundTruthCsv) {
  std::istringstream in(
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
      "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x, "
      "b_w_RS_S_y, b_w_RS_S_z, b_a_RS_S_x, b_a_RS_S_y, b_a_RS_S_z\n"
      "1403715524907143168,0.515356,1.996773,0.971104,0.161996,0.789985,-0.205376,0.554528,"
      "-0.002276,-0.009616,-0.005214,-0.002153,0.020744,0.075806,-0.013337,0.103464,0.093086\n"
      "1403715524912143104, 0.5, 2.0, 1.0, 1, 0, 0, 0\n");
  const Trajectory t = readEurocGroundTruth(in, "data.csv");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].t, 1403715524907143168);
  EXPECT_EQ(t[0].T_w_b.p, Eigen::Vector3d(0.515356, 1.996773, 0.971104));
  const Eigen::Quaterniond q =
      Eigen::Quaterniond(0.161996, 0.789985, -0.205376, 0.554528).normalized();  // w first
  EXPECT_TRUE(t[0].T_w_b.q.isApprox(q, 1e-15));
  EXPECT_EQ(t[1].T_w_b.q.w(), 1.0);

  const Trajectory v102 = readEurocGroundTruth(kDataDir + "/V102_groundtruth.csv");
  EXPECT_EQ(v102.size(), 16702u);
}

TEST(EurocReader, ErrorsNameFileAndLine) {
  const auto read = [](const std::string& text) {
    std::istringstream in(text);
    return readEurocGroundTruth(in, "data.csv");
  };
  EXPECT_EQ(inputErrorOf([&] { read("#t,...\n1403715524.9,0,0,0,1,0,0,0\n"); }),
            "data.csv:2: field 1 ('1403715524.9') is not a time stamp in integer nanoseconds");
  EXPECT_EQ(inputErrorOf([&] { read("1,0,0,0,1,0,0\n"); }),
            "data.csv:1: expected at least 8 comma-separated values 't[ns], px, py, pz, qw, qx, "
            "qy, qz', found 7");
  EXPECT_EQ(inputErrorOf([&] { read("1,0,0,0,1,0,0,0\n2,0,x,0,1,0,0,0\n"); }),
            "data.csv:2: field 3 ('x') is not a number");
}

TEST(KittiReader, KeepsMatricesAsWrittenAndStampsByIndex) {
  const std::string text =
      "1.000000e+00 9.043680e-12 2.326809e-11 5.551115e-17 9.043683e-12 1.000000e+00 "
      "2.392370e-10 3.330669e-16 2.326810e-11 2.392370e-10 9.999999e-01 -4.440892e-16\n"
      "9.999978e-01 5.272628e-04 -2.066935e-03 -4.690294e-02 -5.296506e-04 9.999992e-01 "
      "-1.154865e-03 -2.839928e-02 2.066324e-03 1.155958e-03 9.999971e-01 8.586941e-01\n";
  std::istringstream in(text);
  const PoseMatrices poses = readKittiPoseMatrices(in, "00.txt");
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0](2, 2), 9.999999e-01);  // not re-orthonormalised
  EXPECT_EQ(poses[1](0, 3), -4.690294e-02);
  EXPECT_EQ(poses[1](2, 3), 8.586941e-01);
  EXPECT_EQ(poses[1].row(3), Eigen::RowVector4d(0, 0, 0, 1));

  std::istringstream again(text);
  const Trajectory t = readKittiTrajectory(again, "00.txt");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].t, 0);
  EXPECT_EQ(t[1].t, 1'000'000'000);
  EXPECT_EQ(t[1].T_w_b.p, Eigen::Vector3d(-4.690294e-02, -2.839928e-02, 8.586941e-01));
  EXPECT_NEAR(t[1].T_w_b.q.norm(), 1.0, 1e-15);
  EXPECT_LT((t[1].T_w_b.q.toRotationMatrix() - poses[1].topLeftCorner<3, 3>()).norm(), 1e-6);

  EXPECT_EQ(readKittiTrajectory(kDataDir + "/KITTI_00_gt.txt").size(), 4541u);
}

TEST(KittiReader, ErrorsNameFileAndLine) {
  const auto read = [](const std::string& text) {
    std::istringstream in(text);
    return readKittiPoseMatrices(in, "00.txt");
  };
  EXPECT_EQ(inputErrorOf([&] { read("1 0 0 0 0 1 0 0 0 0 1\n"); }),
            "00.txt:1: expected 12 numbers (row-major 3x4 [R|p]), found 11");
  EXPECT_EQ(inputErrorOf([&] { read("1 0 0 0 0 1 0 0 0 0 1 0\n2 0 0 0 0 1 0 0 0 0 1 0\n"); }),
            "00.txt:2: the 3x3 part is not a rotation matrix (|R^T R - I| or |det R - 1| > "
            "1e-3)");
}

TEST(TumWriter, WritesNineDecimalsAndRoundTrips) {
  Trajectory t(3);
  t[0].t = 5;                    // 5 ns after the epoch: "0.000000005", not "5e-09"
  t[1].t = 1403715523912000000;
  t[1].T_w_b.p = Eigen::Vector3d(458074.6042933629942, 5429380.172093272209, -162.9);
  t[1].T_w_b.q = Eigen::Quaterniond(0.7675102052201291, -0.00504062225471917, 0.000405536961,
                                    -0.6410167802405907).normalized();
  t[2].t = 1403715523912000001;  // one nanosecond later
  t[2].T_w_b.p = Eigen::Vector3d(1e-12, -0.5, 2.0);
  std::ostringstream out;
  writeTumTrajectory(t, out);
  const std::string text = out.str();

  EXPECT_EQ(text.find('e'), std::string::npos) << text;
  std::istringstream lines(text);
  std::string line;
  const std::regex tum_line(R"(^-?\d+\.\d{9}( -?\d+\.\d{9}){7}$)");
  int count = 0;
  while (std::getline(lines, line)) {
    ++count;
    EXPECT_TRUE(std::regex_match(line, tum_line)) << line;
  }
  EXPECT_EQ(count, 3);
  EXPECT_EQ(text.substr(0, 12), "0.000000005 ");
  EXPECT_NE(text.find("\n1403715523.912000000 458074.604293363 5429380.172093272 "),
            std::string::npos);
  EXPECT_NE(text.find("\n1403715523.912000001 "), std::string::npos);

  std::istringstream in(text);
  const Trajectory back = readTumTrajectory(in, "written");
  ASSERT_EQ(back.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(back[i].t, t[i].t);
    EXPECT_LT((back[i].T_w_b.p - t[i].T_w_b.p).cwiseAbs().maxCoeff(), 1.5e-9);  // 9 decimals + ulp at 5e6 m
    EXPECT_LT(back[i].T_w_b.q.angularDistance(t[i].T_w_b.q), 5e-9);
  }
}

TEST(TumWriter, WritesFilesAndReportsUnwritablePaths) {
  const std::string path = ::testing::TempDir() + "/vilog_eval_written.tum";
  Trajectory t(1);
  t[0].t = 42;
  writeTumTrajectory(t, path);
  const Trajectory back = readTumTrajectory(path);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].t, 42);
  std::remove(path.c_str());
  EXPECT_NE(inputErrorOf([&] { writeTumTrajectory(t, "/nonexistent/dir/x.tum"); })
                .find("/nonexistent/dir/x.tum"),
            std::string::npos);
}

TEST(StampParser, ExactInDecimalAndExponentNotation) {
  EXPECT_EQ(parseStampSeconds("1403715529.112143517"), 1403715529112143517);
  EXPECT_EQ(parseStampSeconds("1.403715529112143517e+09"), 1403715529112143517);
  EXPECT_EQ(parseStampSeconds("1.403715529112143517E9"), 1403715529112143517);
  EXPECT_EQ(parseStampSeconds("1403715529112143517e-9"), 1403715529112143517);
  EXPECT_EQ(parseStampSeconds("-1.5e-3"), -1'500'000);
  EXPECT_EQ(parseStampSeconds("+2.5e1"), 25'000'000'000);
  EXPECT_EQ(parseStampSeconds("5e-9"), 5);
  EXPECT_EQ(parseStampSeconds(".5e1"), 5'000'000'000);
  EXPECT_EQ(parseStampSeconds("12"), 12'000'000'000);
  EXPECT_THROW(parseStampSeconds("1e"), std::invalid_argument);
  EXPECT_THROW(parseStampSeconds("1.2.3e4"), std::invalid_argument);
  EXPECT_THROW(parseStampSeconds("e5"), std::invalid_argument);
  EXPECT_THROW(parseStampSeconds("abc"), std::invalid_argument);
  EXPECT_THROW(parseStampSeconds("1e400"), std::invalid_argument);
}

TEST(TrajectoryFormat, ParsesNames) {
  EXPECT_EQ(parseTrajectoryFormat("tum"), TrajectoryFormat::kTum);
  EXPECT_EQ(parseTrajectoryFormat("kitti"), TrajectoryFormat::kKitti);
  EXPECT_EQ(parseTrajectoryFormat("euroc"), TrajectoryFormat::kEuroc);
  EXPECT_EQ(formatName(TrajectoryFormat::kEuroc), "euroc");
  EXPECT_THROW(parseTrajectoryFormat("bag"), std::invalid_argument);
}

}  // namespace
}  // namespace vilog::eval
