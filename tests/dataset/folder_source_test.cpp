// The `folder` source plugin: its parameters, the sensors it serves (by the run's names, in the
// run's tie order, skipping the others), its ConfigErrors, ground truth, and its registration in
// the built library.
#include <dlfcn.h>

#include <filesystem>

#include <boost/dll/import.hpp>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dataset_test_util.h"
#include "folder_source.h"
#include "vilog/dataset/folder_writer.h"
#include "vilog/errors.h"
#include "vilog/plugin_descriptor.h"
#include "vilog/register_plugin.h"

namespace vilog::dataset::test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using sources::FolderSource;

/// imu0 at 0, 10, 20 ns; cam0 and gnss0 at 10 ns; ground truth at 0 and 20 ns.
void writeDataset(const std::string& dir) {
  FolderWriter writer;
  writer.open(dir, {{"imu0", SensorKind::kImu},
                    {"cam0", SensorKind::kCamera},
                    {"gnss0", SensorKind::kGnss}});
  for (Timestamp t : {0, 10, 20}) {
    ImuSample s;
    s.stamp = t;
    writer.write({"imu0", s});
  }
  FeatureFrame f;
  f.stamp = 10;
  writer.write({"cam0", f});
  GnssFix g;
  g.stamp = 10;
  writer.write({"gnss0", g});
  std::vector<GroundTruthPose> truth(2);
  truth[0].stamp = 0;
  truth[1].stamp = 20;
  truth[1].T_w_b.p = Eigen::Vector3d(1, 2, 3);
  writer.writeGroundTruth(truth);
  writer.close();
}

SensorRequest request(const std::string& name, const std::string& plugin) {
  SensorRequest r;
  r.name = name;
  r.plugin = plugin;
  return r;
}

/// Configures a FolderSource with `path` through the declared schema, as the kernel does.
void configure(FolderSource& source, const std::string& path, const std::string& config_dir) {
  YAML::Node node;
  node["path"] = path;
  PluginContext context;
  context.instance = "source";
  context.config_path = "source";
  context.config_dir = config_dir;
  source.configure(validateParameters(node, source.parameters(), "source"), context);
}

TEST(FolderSourceTest, PathIsRequired) {
  FolderSource source;
  try {
    validateParameters(YAML::Node(), source.parameters(), "source");
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.keyPath(), "source.path");
  }
  // The example parameters validate and configure.
  PluginContext context;
  context.config_path = "source";
  EXPECT_NO_THROW(source.configure(
      validateParameters(YAML::Load(source.exampleParameters()), source.parameters(), "source"),
      context));
}

TEST(FolderSourceTest, ServesTheRunsSensorsInTheRunsTieOrderAndSkipsTheOthers) {
  ScratchDir dir;
  writeDataset(dir.file("data/sim"));
  FolderSource source;
  configure(source, "data/sim", dir.path());  // relative to the config's folder
  SourceContext context;
  context.sensors = {request("gnss0", "gnss"), request("imu0", "imu")};  // no cam0
  source.open(context);
  EXPECT_EQ(fs::path(source.directory()), fs::path(dir.file("data/sim")));

  std::vector<std::string> order;
  Measurement m;
  while (source.next(m)) order.push_back(m.sensor + "@" + std::to_string(stampOf(m.data)));
  EXPECT_EQ(order, (std::vector<std::string>{"imu0@0", "gnss0@10", "imu0@10", "imu0@20"}));

  ASSERT_TRUE(source.timeSpan().has_value());
  EXPECT_EQ(*source.timeSpan(), (std::pair<Timestamp, Timestamp>(0, 20)));
  ASSERT_TRUE(source.hasGroundTruth());
  const auto truth = source.groundTruth();
  ASSERT_EQ(truth.size(), 2u);
  EXPECT_EQ(truth[1].stamp, 20);
  EXPECT_EQ(truth[1].T_w_b.p, Eigen::Vector3d(1, 2, 3));
}

TEST(FolderSourceTest, AbsolutePathIgnoresTheConfigFolder) {
  ScratchDir dir;
  writeDataset(dir.file("abs"));
  FolderSource source;
  configure(source, dir.file("abs"), "/nonexistent/config/dir");
  SourceContext context;
  context.sensors = {request("cam0", "camera")};
  source.open(context);
  Measurement m;
  ASSERT_TRUE(source.next(m));
  EXPECT_EQ(m.sensor, "cam0");
  EXPECT_FALSE(source.next(m));
}

TEST(FolderSourceTest, MissingSensorIsAConfigErrorOnItsKey) {
  ScratchDir dir;
  writeDataset(dir.path());
  FolderSource source;
  configure(source, dir.path(), "");
  SourceContext context;
  context.sensors = {request("imu0", "imu"), request("lidar0", "lidar")};
  try {
    source.open(context);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.keyPath(), "sensors.lidar0");
    EXPECT_THAT(e.expected(), HasSubstr("imu0 (imu), cam0 (camera), gnss0 (gnss)"));
  }
}

TEST(FolderSourceTest, KindMismatchIsAConfigErrorOnThePlugin) {
  ScratchDir dir;
  writeDataset(dir.path());
  FolderSource source;
  configure(source, dir.path(), "");
  SourceContext context;
  context.sensors = {request("cam0", "lidar")};
  try {
    source.open(context);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.keyPath(), "sensors.cam0.plugin");
  }
  // A third-party plugin name is not checked against the kind.
  FolderSource other;
  configure(other, dir.path(), "");
  context.sensors = {request("cam0", "my_camera")};
  EXPECT_NO_THROW(other.open(context));
}

TEST(FolderSourceTest, MissingFolderIsAnInputErrorNamingIt) {
  ScratchDir dir;
  FolderSource source;
  configure(source, "missing", dir.path());
  SourceContext context;
  EXPECT_THAT(messageOf<InputError>([&] { source.open(context); }),
              HasSubstr(dir.file("missing")));
}

TEST(FolderSourceTest, BuiltLibraryRegistersTheFolderSource) {
  const std::string path = std::string(VILOG_TEST_PLUGIN_DIR) + "/libvilog_plugin_folder.so";
  ASSERT_TRUE(fs::exists(path)) << path;
  {
    boost::dll::shared_library library(path, boost::dll::load_mode::rtld_now |
                                                 boost::dll::load_mode::rtld_local);
    const auto& descriptor = library.get<const VilogPluginDescriptor>("vilog_plugin_descriptor");
    EXPECT_EQ(descriptor.magic, kVilogDescriptorMagic);
    EXPECT_EQ(descriptor.kind, static_cast<std::uint32_t>(PluginKind::kSource));
    EXPECT_STREQ(descriptor.name, "folder");
    EXPECT_STREQ(descriptor.version, "1.0.0");

    ScratchDir dir;
    writeDataset(dir.path());
    auto& create = library.get_alias<detail::PluginFactory>("vilog_create_plugin");
    std::unique_ptr<Plugin> plugin = create();
    auto* source = dynamic_cast<SourcePlugin*>(plugin.get());
    ASSERT_NE(source, nullptr);
    YAML::Node node;
    node["path"] = dir.path();
    PluginContext pc;
    pc.config_path = "source";
    source->configure(validateParameters(node, source->parameters(), "source"), pc);
    SourceContext context;
    context.sensors = {request("imu0", "imu")};
    source->open(context);
    int count = 0;
    Measurement m;
    while (source->next(m)) ++count;
    EXPECT_EQ(count, 3);
    plugin.reset();  // before the library goes
  }
  // Built with -fno-gnu-unique: the library unloads once nothing holds it.
  EXPECT_EQ(dlopen(path.c_str(), RTLD_NOW | RTLD_NOLOAD), nullptr);
}

}  // namespace
}  // namespace vilog::dataset::test
