// Round trips through FolderWriter and FolderReader: every measurement type bit for bit, the
// merge order across streams (ties by sensor order), select(), ground truth, and the index.
#include <algorithm>
#include <filesystem>
#include <limits>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "dataset_test_util.h"
#include "vilog/dataset/folder_reader.h"
#include "vilog/dataset/folder_writer.h"
#include "vilog/dataset/ground_truth_file.h"
#include "vilog/errors.h"

namespace vilog::dataset::test {
namespace {

namespace fs = std::filesystem;

void expectSameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    EXPECT_EQ(bitsOf(a[i]), bitsOf(b[i])) << what << "[" << i << "]: " << a[i] << " vs " << b[i];
  }
}

void expectSame(const ImuSample& a, const ImuSample& b) {
  EXPECT_EQ(a.stamp, b.stamp);
  expectSameBits(a.gyro_b, b.gyro_b, "gyro_b");
  expectSameBits(a.accel_b, b.accel_b, "accel_b");
}

void expectSame(const GnssFix& a, const GnssFix& b) {
  EXPECT_EQ(a.stamp, b.stamp);
  EXPECT_EQ(bitsOf(a.lat_deg), bitsOf(b.lat_deg));
  EXPECT_EQ(bitsOf(a.lon_deg), bitsOf(b.lon_deg));
  EXPECT_EQ(bitsOf(a.h_m), bitsOf(b.h_m));
  EXPECT_EQ(a.status, b.status);
  expectSameBits(Eigen::Map<const Eigen::VectorXd>(a.cov_enu.data(), 9),
                 Eigen::Map<const Eigen::VectorXd>(b.cov_enu.data(), 9), "cov_enu");
}

void expectSame(const FeatureFrame& a, const FeatureFrame& b) {
  EXPECT_EQ(a.stamp, b.stamp);
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  ASSERT_EQ(a.features.size(), b.features.size());
  for (std::size_t i = 0; i < a.features.size(); ++i) {
    EXPECT_EQ(a.features[i].id, b.features[i].id);
    expectSameBits(a.features[i].uv, b.features[i].uv, "uv");
    expectSameBits(a.features[i].velocity_px, b.features[i].velocity_px, "velocity_px");
  }
}

void expectSame(const Image& a, const Image& b) {
  EXPECT_EQ(a.stamp, b.stamp);
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.channels, b.channels);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.data, b.data);
}

void expectSame(const PointCloud& a, const PointCloud& b) {
  EXPECT_EQ(a.stamp, b.stamp);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const LidarPoint& p = a.points[i];
    const LidarPoint& q = b.points[i];
    EXPECT_EQ(bitsOf(p.x), bitsOf(q.x));
    EXPECT_EQ(bitsOf(p.y), bitsOf(q.y));
    EXPECT_EQ(bitsOf(p.z), bitsOf(q.z));
    EXPECT_EQ(bitsOf(p.intensity), bitsOf(q.intensity));
    EXPECT_EQ(bitsOf(p.time_offset_s), bitsOf(q.time_offset_s));
    EXPECT_EQ(p.ring, q.ring);
  }
}

void expectSame(const Measurement& a, const Measurement& b) {
  ASSERT_EQ(a.sensor, b.sensor);
  ASSERT_EQ(a.data.index(), b.data.index()) << a.sensor;
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        expectSame(x, std::get<T>(b.data));
      },
      a.data);
}

std::vector<Measurement> readAll(FolderReader& reader) {
  std::vector<Measurement> out;
  Measurement m;
  while (reader.next(m)) out.push_back(m);
  return out;
}

const std::vector<SensorSpec> kSuite = {{"imu0", SensorKind::kImu},
                                        {"cam0", SensorKind::kCamera},
                                        {"cam1", SensorKind::kCamera},
                                        {"lidar0", SensorKind::kLidar},
                                        {"gnss0", SensorKind::kGnss}};

/// Random measurements of every type, stamps on a 5 ms grid so that streams tie often.
std::vector<Measurement> randomMeasurements(RandomValues& random, int per_stream) {
  std::vector<Measurement> out;
  std::mt19937 rng(7);
  for (const SensorSpec& s : kSuite) {
    Timestamp stamp = 1'700'000'000'000'000'000LL;  // ns since the Unix epoch, 2023
    for (int k = 0; k < per_stream; ++k) {
      stamp += 5'000'000LL * static_cast<Timestamp>(rng() % 3);  // 0: a tie within the stream
      Measurement m;
      m.sensor = s.name;
      if (s.name == "imu0") {
        ImuSample x;
        x.stamp = stamp;
        for (int i = 0; i < 3; ++i) x.gyro_b[i] = random.real();
        for (int i = 0; i < 3; ++i) x.accel_b[i] = random.real();
        m.data = x;
      } else if (s.name == "cam0") {
        FeatureFrame x;
        x.stamp = stamp;
        x.width = 1920;
        x.height = 1200;
        const int n = k == 1 ? 0 : static_cast<int>(rng() % 6);  // one empty frame
        for (int i = 0; i < n; ++i) {
          Feature f;
          f.id = random.u64();
          f.uv = Eigen::Vector2d(random.real(), random.real());
          f.velocity_px = Eigen::Vector2d(random.real(), random.real());
          x.features.push_back(f);
        }
        m.data = x;
      } else if (s.name == "cam1") {
        Image x;
        x.stamp = stamp;
        x.width = 3 + k;
        x.height = 2;
        x.channels = k % 2 == 0 ? 1 : 3;
        x.step = x.width * x.channels + 1;  // a padded row
        for (int i = 0; i < x.step * x.height; ++i) x.data.push_back(rng() & 0xff);
        m.data = x;
      } else if (s.name == "lidar0") {
        PointCloud x;
        x.stamp = stamp;
        const int n = static_cast<int>(rng() % 40);
        for (int i = 0; i < n; ++i) {
          LidarPoint p;
          p.x = random.single();
          p.y = random.single();
          p.z = random.single();
          p.intensity = random.single();
          p.time_offset_s = random.single();
          p.ring = static_cast<std::uint16_t>(rng());
          x.points.push_back(p);
        }
        m.data = x;
      } else {
        GnssFix x;
        x.stamp = stamp;
        x.lat_deg = random.real();
        x.lon_deg = random.real();
        x.h_m = random.real();
        x.status = static_cast<int>(rng() % 7) - 1;
        for (int i = 0; i < 9; ++i) x.cov_enu.data()[i] = random.real();
        m.data = x;
      }
      out.push_back(std::move(m));
    }
  }
  return out;
}

int sensorIndex(const std::string& name) {
  for (std::size_t i = 0; i < kSuite.size(); ++i) {
    if (kSuite[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

TEST(FolderRoundTrip, EveryMeasurementTypeIsBitExactAndMergedInOrder) {
  ScratchDir dir;
  RandomValues random(42);
  const std::vector<Measurement> written = randomMeasurements(random, 30);

  // Write the streams interleaved in a scrambled but per-stream ordered way: round-robin.
  FolderWriter writer;
  writer.open(dir.path(), kSuite);
  std::vector<std::size_t> next(kSuite.size(), 0);
  bool any = true;
  while (any) {
    any = false;
    for (std::size_t s = kSuite.size(); s-- > 0;) {
      const std::size_t index = s * 30 + next[s];
      if (next[s] < 30) {
        writer.write(written[index]);
        ++next[s];
        any = true;
      }
    }
  }
  writer.close();

  // Expected order: by stamp, ties by the order of the sensors given to open(), then by the
  // order within the stream (a stable sort of the per-stream blocks).
  std::vector<Measurement> expected = written;
  std::stable_sort(expected.begin(), expected.end(),
                   [](const Measurement& a, const Measurement& b) {
                     const Timestamp ta = stampOf(a.data);
                     const Timestamp tb = stampOf(b.data);
                     return ta != tb ? ta < tb : sensorIndex(a.sensor) < sensorIndex(b.sensor);
                   });

  FolderReader reader;
  reader.open(dir.path());
  const std::vector<Measurement> read = readAll(reader);
  ASSERT_EQ(read.size(), expected.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    SCOPED_TRACE("measurement " + std::to_string(i));
    expectSame(read[i], expected[i]);
  }
  Measurement extra;
  EXPECT_FALSE(reader.next(extra));
}

TEST(FolderRoundTrip, IndexListsStreamsInOrderWithCountsAndStamps) {
  ScratchDir dir;
  RandomValues random(3);
  const std::vector<Measurement> written = randomMeasurements(random, 4);
  FolderWriter writer;
  writer.open(dir.path(), kSuite);
  YAML::Node metadata;
  metadata["scenario"] = "urban";
  metadata["seed"] = 7;
  writer.setMetadata(metadata);
  for (const Measurement& m : written) writer.write(m);
  writer.close();

  const DatasetIndex index = readIndex(dir.path());
  EXPECT_EQ(index.version, kFormatVersion);
  ASSERT_EQ(index.sensors.size(), kSuite.size());
  const char* files[] = {"imu0.csv", "cam0.features.bin", "cam1.images.bin", "lidar0.bin",
                         "gnss0.csv"};
  const StreamPayload payloads[] = {StreamPayload::kImu, StreamPayload::kFeatures,
                                    StreamPayload::kImages, StreamPayload::kPointClouds,
                                    StreamPayload::kGnss};
  for (std::size_t i = 0; i < kSuite.size(); ++i) {
    const StreamInfo& s = index.sensors[i];
    EXPECT_EQ(s.name, kSuite[i].name);
    EXPECT_EQ(s.kind, kSuite[i].kind);
    EXPECT_EQ(s.payload, payloads[i]);
    EXPECT_EQ(s.file, files[i]);
    EXPECT_TRUE(fs::exists(dir.file(files[i])));
    EXPECT_EQ(s.count, 4u);
    EXPECT_EQ(s.first_stamp, stampOf(written[i * 4].data));
    EXPECT_EQ(s.last_stamp, stampOf(written[i * 4 + 3].data));
  }
  EXPECT_FALSE(index.has_ground_truth);
  EXPECT_EQ(index.metadata["scenario"].as<std::string>(), "urban");
  EXPECT_EQ(index.metadata["seed"].as<int>(), 7);

  // The CSV files start with the documented header lines.
  EXPECT_EQ(readText(dir.file("imu0.csv")).substr(0, 27), "stamp_ns,gx,gy,gz,ax,ay,az\n");
  EXPECT_EQ(readText(dir.file("gnss0.csv")).rfind("stamp_ns,lat_deg,lon_deg,h_m,status,cov_ee,", 0),
            0u);
  // The LiDAR file starts with its magic and version 1, little-endian.
  const std::string lidar = readText(dir.file("lidar0.bin"));
  EXPECT_EQ(lidar.substr(0, 8), "VILOGPCL");
  EXPECT_EQ(lidar.substr(8, 4), std::string("\x01\x00\x00\x00", 4));
  EXPECT_EQ(lidar.substr(12, 4), std::string("\x16\x00\x00\x00", 4));  // 22-byte points
}

TEST(FolderRoundTrip, KnownValuesHaveTheDocumentedBytes) {
  ScratchDir dir;
  FolderWriter writer;
  writer.open(dir.path(), {{"imu0", SensorKind::kImu}, {"lidar0", SensorKind::kLidar}});
  ImuSample imu;
  imu.stamp = 1'000'000'001;
  imu.gyro_b = Eigen::Vector3d(0.1, -0.0, 1e-300);
  imu.accel_b = Eigen::Vector3d(9.80665, 2.5, -3.0);
  writer.write({"imu0", imu});
  PointCloud cloud;
  cloud.stamp = -2;
  LidarPoint p;
  p.x = 1.0f;
  p.y = -2.0f;
  p.z = 0.5f;
  p.intensity = 0.0f;
  p.time_offset_s = 0.25f;
  p.ring = 0x0102;
  cloud.points.push_back(p);
  writer.write({"lidar0", cloud});
  writer.close();

  EXPECT_EQ(readText(dir.file("imu0.csv")),
            "stamp_ns,gx,gy,gz,ax,ay,az\n1000000001,0.1,-0,1e-300,9.80665,2.5,-3\n");
  const std::string expected_cloud =
      std::string("VILOGPCL\x01\x00\x00\x00\x16\x00\x00\x00", 16) +
      std::string("\xfe\xff\xff\xff\xff\xff\xff\xff", 8) +  // stamp -2
      std::string("\x01\x00\x00\x00", 4) +                  // one point
      std::string("\x00\x00\x80\x3f", 4) +                  // 1.0f
      std::string("\x00\x00\x00\xc0", 4) +                  // -2.0f
      std::string("\x00\x00\x00\x3f", 4) +                  // 0.5f
      std::string("\x00\x00\x00\x00", 4) +                  // 0.0f
      std::string("\x00\x00\x80\x3e", 4) +                  // 0.25f
      std::string("\x02\x01", 2);                           // ring 0x0102
  EXPECT_EQ(readText(dir.file("lidar0.bin")), expected_cloud);
}

TEST(FolderMerge, TiesFollowTheSensorOrderAndTheFileOrder) {
  ScratchDir dir;
  FolderWriter writer;
  // Not alphabetical, not the kinds' order: the given order is what counts.
  writer.open(dir.path(), {{"gnss0", SensorKind::kGnss},
                           {"imu0", SensorKind::kImu},
                           {"cam0", SensorKind::kCamera}});
  auto imu = [](Timestamp t, double gx) {
    ImuSample s;
    s.stamp = t;
    s.gyro_b.x() = gx;
    return Measurement{"imu0", s};
  };
  auto cam = [](Timestamp t) {
    FeatureFrame f;
    f.stamp = t;
    return Measurement{"cam0", f};
  };
  auto gnss = [](Timestamp t) {
    GnssFix g;
    g.stamp = t;
    return Measurement{"gnss0", g};
  };
  // Written stream by stream, in the opposite of the tie order.
  writer.write(cam(100));
  writer.write(cam(200));
  writer.write(imu(50, 1.0));
  writer.write(imu(100, 2.0));
  writer.write(imu(100, 3.0));  // a tie within the stream: file order
  writer.write(imu(200, 4.0));
  writer.write(gnss(100));
  writer.write(gnss(300));
  writer.close();

  FolderReader reader;
  reader.open(dir.path());
  std::vector<std::string> order;
  for (const Measurement& m : readAll(reader)) {
    std::ostringstream s;
    s << m.sensor << "@" << stampOf(m.data);
    if (m.sensor == "imu0") s << "/" << std::get<ImuSample>(m.data).gyro_b.x();
    order.push_back(s.str());
  }
  const std::vector<std::string> expected = {"imu0@50/1",   "gnss0@100", "imu0@100/2",
                                             "imu0@100/3",  "cam0@100",  "imu0@200/4",
                                             "cam0@200",    "gnss0@300"};
  EXPECT_EQ(order, expected);
}

TEST(FolderMerge, SelectKeepsTheNamedStreamsInTheGivenTieOrder) {
  ScratchDir dir;
  FolderWriter writer;
  writer.open(dir.path(), {{"imu0", SensorKind::kImu},
                           {"cam0", SensorKind::kCamera},
                           {"gnss0", SensorKind::kGnss}});
  for (Timestamp t : {10, 20}) {
    ImuSample s;
    s.stamp = t;
    writer.write({"imu0", s});
    FeatureFrame f;
    f.stamp = t;
    writer.write({"cam0", f});
    GnssFix g;
    g.stamp = t;
    writer.write({"gnss0", g});
  }
  writer.close();

  FolderReader reader;
  reader.open(dir.path());
  reader.select({"cam0", "imu0"});
  std::vector<std::string> order;
  for (const Measurement& m : readAll(reader)) {
    order.push_back(m.sensor + "@" + std::to_string(stampOf(m.data)));
  }
  EXPECT_EQ(order, (std::vector<std::string>{"cam0@10", "imu0@10", "cam0@20", "imu0@20"}));
  // sensors() still lists the whole data set.
  EXPECT_EQ(reader.sensors().size(), 3u);

  FolderReader other;
  other.open(dir.path());
  EXPECT_THROW(other.select({"lidar0"}), std::invalid_argument);
  EXPECT_THROW(other.select({"imu0", "imu0"}), std::invalid_argument);
}

TEST(FolderRoundTrip, GroundTruthIsExact) {
  ScratchDir dir;
  RandomValues random(11);
  std::vector<GroundTruthPose> poses;
  Timestamp t = 1'403'715'523'912'000'001LL;
  for (int i = 0; i < 50; ++i) {
    GroundTruthPose pose;
    pose.stamp = t;
    t += i % 5 == 0 ? 0 : 4'999'999;  // ties allowed, odd nanoseconds kept
    pose.T_w_b.p = Eigen::Vector3d(random.real(), random.real(), random.real());
    pose.T_w_b.q.coeffs() << random.real(), random.real(), random.real(), random.real();
    poses.push_back(pose);
  }
  FolderWriter writer;
  writer.open(dir.path(), {{"imu0", SensorKind::kImu}});
  writer.writeGroundTruth(poses);
  writer.close();

  FolderReader reader;
  reader.open(dir.path());
  ASSERT_TRUE(reader.hasGroundTruth());
  const auto& read = reader.groundTruth();
  ASSERT_EQ(read.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(read[i].stamp, poses[i].stamp);
    expectSameBits(read[i].T_w_b.p, poses[i].T_w_b.p, "p");
    expectSameBits(read[i].T_w_b.q.coeffs(), poses[i].T_w_b.q.coeffs(), "q");
  }
  // TUM text: seconds with exactly nine decimals, never exponent notation; x y z w order.
  const std::string text = readText(dir.file("groundtruth.tum"));
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line.front(), '#');
  std::getline(lines, line);
  EXPECT_TRUE(std::regex_search(line, std::regex("^1403715523\\.912000001 ")));
  const DatasetIndex index = readIndex(dir.path());
  EXPECT_TRUE(index.has_ground_truth);
  EXPECT_EQ(index.ground_truth_file, "groundtruth.tum");
  EXPECT_EQ(index.ground_truth_count, poses.size());

  // A known pose reads back as TUM writes it.
  GroundTruthPose known;
  known.stamp = 12'500'000'000LL;
  known.T_w_b.p = Eigen::Vector3d(1.5, -2.0, 0.25);
  known.T_w_b.q = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);  // w x y z
  writeGroundTruthFile(dir.file("one.tum"), {known});
  EXPECT_EQ(readText(dir.file("one.tum")),
            "# timestamp_s tx ty tz qx qy qz qw\n12.500000000 1.5 -2 0.25 0.5 -0.5 0.5 0.5\n");
}

TEST(FolderRoundTrip, EmptyStreamsAndTimeSpan) {
  ScratchDir dir;
  FolderWriter writer;
  writer.open(dir.path(), {{"imu0", SensorKind::kImu},
                           {"cam0", SensorKind::kCamera},
                           {"lidar0", SensorKind::kLidar}});
  ImuSample s;
  s.stamp = 5;
  writer.write({"imu0", s});
  s.stamp = 9;
  writer.write({"imu0", s});
  PointCloud c;
  c.stamp = 3;
  writer.write({"lidar0", c});  // an empty cloud is still a record
  const auto streams = writer.streams();
  ASSERT_EQ(streams.size(), 3u);
  EXPECT_EQ(streams[0].count, 2u);
  EXPECT_EQ(streams[1].count, 0u);
  writer.close();

  // A camera that never delivered gets an empty features file.
  EXPECT_TRUE(fs::exists(dir.file("cam0.features.bin")));
  FolderReader reader;
  reader.open(dir.path());
  ASSERT_TRUE(reader.timeSpan().has_value());
  EXPECT_EQ(reader.timeSpan()->first, 3);
  EXPECT_EQ(reader.timeSpan()->second, 9);
  const auto all = readAll(reader);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].sensor, "lidar0");
  EXPECT_TRUE(std::get<PointCloud>(all[0].data).points.empty());

  FolderReader only_camera;
  only_camera.open(dir.path());
  only_camera.select({"cam0"});
  EXPECT_FALSE(only_camera.timeSpan().has_value());
  Measurement m;
  EXPECT_FALSE(only_camera.next(m));
}

TEST(FolderWriterTest, ReopeningRemovesTheStaleIndexUntilClose) {
  ScratchDir dir;
  {
    FolderWriter writer;
    writer.open(dir.path(), {{"imu0", SensorKind::kImu}});
    writer.close();
  }
  ASSERT_TRUE(fs::exists(dir.file("dataset.yaml")));
  {
    FolderWriter writer;
    writer.open(dir.path(), {{"imu0", SensorKind::kImu}});
    EXPECT_FALSE(fs::exists(dir.file("dataset.yaml")));
    // Destroyed without close(): no index, so the folder is not a data set.
  }
  FolderReader reader;
  EXPECT_THROW(reader.open(dir.path()), InputError);
}

TEST(FolderWriterTest, CreatesNestedFolders) {
  ScratchDir dir;
  const std::string nested = dir.file("a/b/c");
  FolderWriter writer;
  writer.open(nested, {{"gnss0", SensorKind::kGnss}});
  writer.close();
  FolderReader reader;
  reader.open(nested);
  EXPECT_EQ(reader.sensors().at(0).kind, SensorKind::kGnss);
}

}  // namespace
}  // namespace vilog::dataset::test
