#include "vilog/pose_parameter.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <string>

#include "vilog/errors.h"

namespace vilog {
namespace {

// The ConfigError's text, or "" when the node is accepted.
std::string errorOf(const std::string& yaml) {
  try {
    readPoseParameter(YAML::Load(yaml), "sensors.lidar0.T_b_l");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(PoseParameter, MatrixRowsSixteenNumbersAndPQAgree) {
  const Pose rows = readPoseParameter(
      YAML::Load("{matrix: [[0, -1, 0, 0.1], [1, 0, 0, -0.2], [0, 0, 1, 0.3], [0, 0, 0, 1]]}"),
      "T");
  const Pose flat = readPoseParameter(
      YAML::Load("{matrix: [0, -1, 0, 0.1, 1, 0, 0, -0.2, 0, 0, 1, 0.3, 0, 0, 0, 1]}"), "T");
  const double s = std::sqrt(0.5);
  const Pose pq = readPoseParameter(
      YAML::Load("{p: [0.1, -0.2, 0.3], q: [0, 0, " + std::to_string(s) + ", " +
                 std::to_string(s) + "]}"),
      "T");
  for (const Pose* T : {&rows, &flat, &pq}) {
    EXPECT_LT((T->p - Eigen::Vector3d(0.1, -0.2, 0.3)).norm(), 1e-12);
    EXPECT_LT(T->q.angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()))), 1e-6);
  }
  const Pose identity = readPoseParameter(YAML::Load("{p: [1, 2, 3]}"), "T");
  EXPECT_LT(identity.q.angularDistance(Eigen::Quaterniond::Identity()), 1e-12);
}

TEST(PoseParameter, BadNodesNameTheirKey) {
  EXPECT_NE(errorOf("[1, 2, 3]").find("sensors.lidar0.T_b_l"), std::string::npos);
  EXPECT_NE(errorOf("{p: [1, 2]}").find("sensors.lidar0.T_b_l.p"), std::string::npos);
  EXPECT_NE(errorOf("{q: [0, 0, 0, 2]}").find("unit quaternion"), std::string::npos);
  EXPECT_NE(errorOf("{q: [0, 0, 1]}").find("sensors.lidar0.T_b_l.q"), std::string::npos);
  EXPECT_NE(errorOf("{p: [a, 2, 3]}").find("sensors.lidar0.T_b_l.p"), std::string::npos);
  EXPECT_NE(errorOf("{matrix: [1, 0, 0]}").find("sensors.lidar0.T_b_l.matrix"), std::string::npos);
  // Not a rotation (a scale), a mirror, and a last row that is not 0 0 0 1.
  EXPECT_NE(errorOf("{matrix: [2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}").find("rotation"),
            std::string::npos);
  EXPECT_NE(errorOf("{matrix: [-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}").find("rotation"),
            std::string::npos);
  EXPECT_NE(errorOf("{matrix: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 1]}").find("last row"),
            std::string::npos);
  EXPECT_EQ(errorOf("{matrix: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}"), "");
}

}  // namespace
}  // namespace vilog
