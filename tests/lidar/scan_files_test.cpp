#include "scan_files.h"

#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "lidar_test_scene.h"

namespace vilog::lidar {
namespace {

std::string tempFile(const std::string& name, const std::string& content) {
  const std::string path = std::string(VILOG_BINARY_DIR) + "/" + name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

TEST(ScanFiles, ReadsTheSharedScans) {
  const PointCloud kitti = readKittiBin(test::sharedData("lidar/kitti_hdl64_patchworkpp/000000.bin"));
  EXPECT_EQ(kitti.points.size(), 124668u);  // the README's count
  const PointCloud pcd = readPcd(test::sharedData("lidar/fast_gicp_pair/251370668.pcd"));
  EXPECT_EQ(pcd.points.size(), 69088u);
}

TEST(ScanFiles, ReadsAsciiPcdWithRingAndTime) {
  const std::string path = tempFile("lidar_ascii.pcd",
                                    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity ring time\nSIZE 4 4 4 4 2 4\n"
                                    "TYPE F F F F U F\nCOUNT 1 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n"
                                    "1 2 3 0.5 7 0.01\n4 5 6 0.25 9 0.02\n");
  const PointCloud cloud = readPcd(path);
  ASSERT_EQ(cloud.points.size(), 2u);
  EXPECT_FLOAT_EQ(cloud.points[1].x, 4.f);
  EXPECT_EQ(cloud.points[1].ring, 9);
  EXPECT_FLOAT_EQ(cloud.points[1].time_offset_s, 0.02f);
}

TEST(ScanFiles, BadFilesAreNamedInTheError) {
  const std::string odd = tempFile("lidar_odd.bin", std::string(15, '\0'));
  try {
    readKittiBin(odd);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(odd), std::string::npos) << e.what();
  }
  const std::string compressed = tempFile("lidar_compressed.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nDATA binary_compressed\n");
  EXPECT_THROW(readPcd(compressed), std::runtime_error);
  const std::string no_z = tempFile("lidar_noz.pcd", "FIELDS x y\nSIZE 4 4\nTYPE F F\nPOINTS 0\nDATA ascii\n");
  EXPECT_THROW(readPcd(no_z), std::runtime_error);
  EXPECT_THROW(readPcd(std::string(VILOG_BINARY_DIR) + "/no_such.pcd"), std::runtime_error);
}

}  // namespace
}  // namespace vilog::lidar
