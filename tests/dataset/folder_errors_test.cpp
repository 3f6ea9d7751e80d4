// Every way a data-set folder can be wrong gives an InputError naming the file and the line or
// byte offset (and the stamp, once known); the writer refuses what the reader would refuse.
#include <filesystem>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dataset_test_util.h"
#include "vilog/dataset/folder_reader.h"
#include "vilog/dataset/folder_writer.h"
#include "vilog/errors.h"

namespace vilog::dataset::test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

ImuSample imuAt(Timestamp t) {
  ImuSample s;
  s.stamp = t;
  s.gyro_b = Eigen::Vector3d(0.01, 0.02, 0.03);
  s.accel_b = Eigen::Vector3d(0.1, 0.2, 9.8);
  return s;
}

PointCloud cloudAt(Timestamp t, int points) {
  PointCloud c;
  c.stamp = t;
  for (int i = 0; i < points; ++i) {
    LidarPoint p;
    p.x = static_cast<float>(i);
    p.y = 1.0f;
    p.z = -1.0f;
    p.ring = static_cast<std::uint16_t>(i % 16);
    c.points.push_back(p);
  }
  return c;
}

/// imu0: 5 samples at 1000..5000 ns (CSV lines 2..6); lidar0: 3 clouds of 10 points at 1500,
/// 2500, 3500 ns; gnss0: 2 fixes.
void writeSmallDataset(const std::string& dir) {
  FolderWriter writer;
  writer.open(dir, {{"imu0", SensorKind::kImu},
                    {"lidar0", SensorKind::kLidar},
                    {"gnss0", SensorKind::kGnss}});
  for (int k = 1; k <= 5; ++k) writer.write({"imu0", imuAt(1000 * k)});
  for (int k = 0; k < 3; ++k) writer.write({"lidar0", cloudAt(1500 + 1000 * k, 10)});
  GnssFix g;
  g.stamp = 1200;
  writer.write({"gnss0", g});
  g.stamp = 2200;
  writer.write({"gnss0", g});
  writer.close();
}

/// Opens and reads the whole folder; returns the InputError's message.
std::string readError(const std::string& dir) {
  return messageOf<InputError>([&] {
    FolderReader reader;
    reader.open(dir);
    Measurement m;
    while (reader.next(m)) {
    }
  });
}

constexpr std::uint64_t kLidarHeader = 16;
constexpr std::uint64_t kCloudBytes = 12 + 10 * 22;

TEST(FolderReaderErrors, MissingFolder) {
  ScratchDir dir;
  const std::string missing = dir.file("nope");
  const std::string message = readError(missing);
  EXPECT_THAT(message, HasSubstr(missing));
  EXPECT_THAT(message, HasSubstr("no such data-set folder"));
}

TEST(FolderReaderErrors, MissingIndex) {
  ScratchDir dir;
  EXPECT_THAT(readError(dir.path()), HasSubstr(dir.file("dataset.yaml") + ": missing"));
}

TEST(FolderReaderErrors, MissingStreamFile) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  fs::remove(dir.file("lidar0.bin"));
  EXPECT_THAT(readError(dir.path()), HasSubstr(dir.file("lidar0.bin") + ": cannot open"));
}

TEST(FolderReaderErrors, MissingGroundTruthFile) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  replaceFirst(dir.file("dataset.yaml"), "ground_truth: ~",
               "ground_truth: {file: groundtruth.tum, count: 1}");
  EXPECT_THAT(readError(dir.path()), HasSubstr(dir.file("groundtruth.tum")));
}

TEST(FolderReaderErrors, BadVersion) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  replaceFirst(dir.file("dataset.yaml"), "version: 1", "version: 2");
  const std::string message = readError(dir.path());
  EXPECT_THAT(message, HasSubstr(dir.file("dataset.yaml") + ":"));
  EXPECT_THAT(message, HasSubstr("version 2 is not supported"));
}

TEST(FolderReaderErrors, BadBinaryVersion) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  std::string bytes = readText(dir.file("lidar0.bin"));
  bytes[8] = 9;
  writeText(dir.file("lidar0.bin"), bytes);
  const std::string message = readError(dir.path());
  EXPECT_THAT(message, HasSubstr(dir.file("lidar0.bin") + ": byte offset 8"));
  EXPECT_THAT(message, HasSubstr("version 9"));
}

TEST(FolderReaderErrors, BadMagic) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  std::string bytes = readText(dir.file("lidar0.bin"));
  bytes[0] = 'X';
  writeText(dir.file("lidar0.bin"), bytes);
  EXPECT_THAT(readError(dir.path()), HasSubstr("not a vilog point_clouds file"));
}

TEST(FolderReaderErrors, UnknownKind) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  replaceFirst(dir.file("dataset.yaml"), "kind: lidar", "kind: sonar");
  const std::string message = readError(dir.path());
  EXPECT_THAT(message, HasSubstr(dir.file("dataset.yaml") + ":"));
  EXPECT_THAT(message, HasSubstr("unknown kind 'sonar'"));
}

TEST(FolderReaderErrors, PayloadNotFittingKind) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  replaceFirst(dir.file("dataset.yaml"), "payload: point_clouds", "payload: features");
  EXPECT_THAT(readError(dir.path()), HasSubstr("does not fit kind 'lidar'"));
}

TEST(FolderReaderErrors, UnknownIndexKey) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  replaceFirst(dir.file("dataset.yaml"), "version: 1", "version: 1\nextra: 3");
  EXPECT_THAT(readError(dir.path()), HasSubstr("unknown key 'extra'"));
}

TEST(FolderReaderErrors, InvalidYaml) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  writeText(dir.file("dataset.yaml"), "format: vilog-dataset\nsensors: [\n");
  EXPECT_THAT(readError(dir.path()), HasSubstr("invalid YAML"));
}

TEST(FolderReaderErrors, TruncatedLidarInsidePoints) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  const std::string path = dir.file("lidar0.bin");
  ASSERT_EQ(fs::file_size(path), kLidarHeader + 3 * kCloudBytes);
  fs::resize_file(path, kLidarHeader + 2 * kCloudBytes + 12 + 5 * 22);  // half the 3rd cloud
  const std::string message = readError(dir.path());
  EXPECT_THAT(message, HasSubstr(path + ": byte offset " +
                                 std::to_string(kLidarHeader + 2 * kCloudBytes)));
  EXPECT_THAT(message, HasSubstr("point cloud 3, stamp 3500 ns"));
  EXPECT_THAT(message, HasSubstr("truncated"));
}

TEST(FolderReaderErrors, TruncatedLidarInsideCloudHeader) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  const std::string path = dir.file("lidar0.bin");
  fs::resize_file(path, kLidarHeader + kCloudBytes + 7);
  const std::string message = readError(dir.path());
  EXPECT_THAT(message, HasSubstr(path + ": byte offset " +
                                 std::to_string(kLidarHeader + kCloudBytes)));
  EXPECT_THAT(message, HasSubstr("truncated cloud header: 7 of 12 bytes"));
}

TEST(FolderReaderErrors, TruncatedLidarHeader) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  fs::resize_file(dir.file("lidar0.bin"), 10);
  EXPECT_THAT(readError(dir.path()), HasSubstr("truncated header"));
}

TEST(FolderReaderErrors, LidarCutAtARecordBoundaryDisagreesWithTheCount) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  fs::resize_file(dir.file("lidar0.bin"), kLidarHeader + 2 * kCloudBytes);
  const std::string message = readError(dir.path());
  EXPECT_THAT(message, HasSubstr(dir.file("lidar0.bin")));
  EXPECT_THAT(message, HasSubstr("2 point cloud records, dataset.yaml says 3"));
}

TEST(FolderReaderErrors, CsvCutAtALineBoundaryDisagreesWithTheCount) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  std::string text = readText(dir.file("imu0.csv"));
  text = text.substr(0, text.rfind('\n', text.size() - 2) + 1);  // drop the last line
  writeText(dir.file("imu0.csv"), text);
  EXPECT_THAT(readError(dir.path()), HasSubstr("4 IMU sample records, dataset.yaml says 5"));
}

TEST(FolderReaderErrors, MalformedCsvLineNamesItsLineNumber) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  replaceLine(dir.file("imu0.csv"), 4, "3000,0.01,abc,0.03,0.1,0.2,9.8");
  const std::string message = readError(dir.path());
  EXPECT_THAT(message, HasSubstr(dir.file("imu0.csv") + ":4 (stamp 3000 ns)"));
  EXPECT_THAT(message, HasSubstr("gy 'abc' is not a number"));
}

TEST(FolderReaderErrors, CsvLineWithTooFewFields) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  replaceLine(dir.file("gnss0.csv"), 3, "2200,30.5,114.3,20");
  const std::string message = readError(dir.path());
  EXPECT_THAT(message, HasSubstr(dir.file("gnss0.csv") + ":3"));
  EXPECT_THAT(message, HasSubstr("4 fields, expected 14"));
}

TEST(FolderReaderErrors, CsvBadStamp) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  replaceLine(dir.file("imu0.csv"), 2, "1.5e3,0.01,0.02,0.03,0.1,0.2,9.8");
  EXPECT_THAT(readError(dir.path()), HasSubstr(":2: stamp_ns '1.5e3' is not an integer"));
}

TEST(FolderReaderErrors, CsvWrongHeader) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  replaceLine(dir.file("imu0.csv"), 1, "t,gx,gy,gz,ax,ay,az");
  EXPECT_THAT(readError(dir.path()), HasSubstr(dir.file("imu0.csv") + ":1: header is"));
}

TEST(FolderReaderErrors, NaNInCsv) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  replaceLine(dir.file("imu0.csv"), 5, "4000,0.01,0.02,0.03,nan,0.2,9.8");
  const std::string message = readError(dir.path());
  EXPECT_THAT(message, HasSubstr(dir.file("imu0.csv") + ":5 (stamp 4000 ns)"));
  EXPECT_THAT(message, HasSubstr("ax is NaN"));
}

TEST(FolderReaderErrors, InfinityInGnss) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  replaceLine(dir.file("gnss0.csv"), 2, "1200,0,0,inf,1,1,0,0,0,1,0,0,0,1");
  EXPECT_THAT(readError(dir.path()), HasSubstr(":2 (stamp 1200 ns): h_m is infinite"));
}

TEST(FolderReaderErrors, NaNInLidarPoint) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  std::string bytes = readText(dir.file("lidar0.bin"));
  // Point 4 of cloud 2: its z (offset 8 in the point) becomes a quiet NaN (0x7fc00000).
  const std::size_t at = kLidarHeader + kCloudBytes + 12 + 4 * 22 + 8;
  bytes.replace(at, 4, std::string("\x00\x00\xc0\x7f", 4));
  writeText(dir.file("lidar0.bin"), bytes);
  const std::string message = readError(dir.path());
  EXPECT_THAT(message, HasSubstr("point cloud 2, stamp 2500 ns"));
  EXPECT_THAT(message, HasSubstr("point 4 (byte offset " + std::to_string(at - 8) + ")"));
  EXPECT_THAT(message, HasSubstr("NaN"));
}

TEST(FolderReaderErrors, OutOfOrderCsvStamp) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  replaceLine(dir.file("imu0.csv"), 4, "1500,0.01,0.02,0.03,0.1,0.2,9.8");
  const std::string message = readError(dir.path());
  EXPECT_THAT(message, HasSubstr(dir.file("imu0.csv") + ":4 (stamp 1500 ns)"));
  EXPECT_THAT(message, HasSubstr("before the previous stamp 2000 ns"));
}

TEST(FolderReaderErrors, OutOfOrderBinaryStamp) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  std::string bytes = readText(dir.file("lidar0.bin"));
  // Cloud 3's stamp 3500 becomes 100 (little-endian int64).
  const std::size_t at = kLidarHeader + 2 * kCloudBytes;
  bytes.replace(at, 8, std::string("\x64\x00\x00\x00\x00\x00\x00\x00", 8));
  writeText(dir.file("lidar0.bin"), bytes);
  const std::string message = readError(dir.path());
  EXPECT_THAT(message, HasSubstr("byte offset " + std::to_string(at)));
  EXPECT_THAT(message, HasSubstr("stamp 100 ns is before the previous stamp 2500 ns"));
}

TEST(FolderReaderErrors, FirstStampDisagreesWithIndex) {
  ScratchDir dir;
  writeSmallDataset(dir.path());
  replaceLine(dir.file("imu0.csv"), 2, "999,0.01,0.02,0.03,0.1,0.2,9.8");
  EXPECT_THAT(readError(dir.path()), HasSubstr("differs from first_stamp_ns 1000"));
}

TEST(FolderReaderErrors, MalformedGroundTruthLine) {
  ScratchDir dir;
  FolderWriter writer;
  writer.open(dir.path(), {{"imu0", SensorKind::kImu}});
  std::vector<GroundTruthPose> poses(3);
  poses[0].stamp = 0;
  poses[1].stamp = 10;
  poses[2].stamp = 20;
  writer.writeGroundTruth(poses);
  writer.close();
  replaceLine(dir.file("groundtruth.tum"), 3, "0.000000010 0 0 x 0 0 0 1");
  const std::string message = readError(dir.path());
  EXPECT_THAT(message, HasSubstr(dir.file("groundtruth.tum") + ":3"));
  EXPECT_THAT(message, HasSubstr("tz 'x' is not a number"));
}

TEST(FolderWriterErrors, OutOfOrderWrite) {
  ScratchDir dir;
  FolderWriter writer;
  writer.open(dir.path(), {{"imu0", SensorKind::kImu}});
  writer.write({"imu0", imuAt(2000)});
  writer.write({"imu0", imuAt(2000)});  // equal is fine
  const std::string message =
      messageOf<InputError>([&] { writer.write({"imu0", imuAt(1999)}); });
  EXPECT_THAT(message, HasSubstr("sensor 'imu0', stamp 1999 ns"));
  EXPECT_THAT(message, HasSubstr("previous stamp 2000 ns"));
}

TEST(FolderWriterErrors, WrongPayloadUnknownSensorAndNaN) {
  ScratchDir dir;
  FolderWriter writer;
  writer.open(dir.path(), {{"imu0", SensorKind::kImu}, {"cam0", SensorKind::kCamera}});
  EXPECT_THAT(messageOf<InputError>([&] { writer.write({"imu0", cloudAt(5, 1)}); }),
              HasSubstr("cannot hold a point cloud"));
  EXPECT_THAT(messageOf<InputError>([&] { writer.write({"lidar9", cloudAt(5, 1)}); }),
              HasSubstr("sensor 'lidar9'"));
  ImuSample bad = imuAt(10);
  bad.accel_b.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(messageOf<InputError>([&] { writer.write({"imu0", bad}); }),
              HasSubstr("non-finite"));
  FeatureFrame frame;
  frame.stamp = 1;
  writer.write({"cam0", frame});
  Image image;
  image.stamp = 2;
  EXPECT_THAT(messageOf<InputError>([&] { writer.write({"cam0", image}); }),
              HasSubstr("not both"));
}

TEST(FolderWriterErrors, InconsistentImage) {
  ScratchDir dir;
  FolderWriter writer;
  writer.open(dir.path(), {{"cam0", SensorKind::kCamera}});
  Image image;
  image.stamp = 1;
  image.width = 4;
  image.height = 2;
  image.step = 4;
  image.data.resize(7);
  EXPECT_THAT(messageOf<InputError>([&] { writer.write({"cam0", image}); }),
              HasSubstr("7 bytes, step × height is 8"));
}

TEST(FolderWriterErrors, PathThatIsAFile) {
  ScratchDir dir;
  writeText(dir.file("plain"), "x");
  FolderWriter writer;
  EXPECT_THAT(messageOf<InputError>(
                  [&] { writer.open(dir.file("plain"), {{"imu0", SensorKind::kImu}}); }),
              HasSubstr("is not a folder"));
}

TEST(FolderWriterErrors, BadSensorNames) {
  ScratchDir dir;
  FolderWriter writer;
  EXPECT_THROW(writer.open(dir.path(), {{"../x", SensorKind::kImu}}), InputError);
  EXPECT_THROW(writer.open(dir.path(), {{"", SensorKind::kImu}}), InputError);
  EXPECT_THROW(writer.open(dir.path(), {{"imu0", SensorKind::kImu}, {"imu0", SensorKind::kGnss}}),
               InputError);
}

TEST(FolderWriterErrors, GroundTruthOutOfOrder) {
  ScratchDir dir;
  FolderWriter writer;
  writer.open(dir.path(), {});
  std::vector<GroundTruthPose> poses(2);
  poses[0].stamp = 2'000'000'000;
  poses[1].stamp = 1'000'000'000;
  EXPECT_THAT(messageOf<InputError>([&] { writer.writeGroundTruth(poses); }),
              HasSubstr("1.000000000 s is before the previous one at 2.000000000 s"));
}

}  // namespace
}  // namespace vilog::dataset::test
