#include "plugin_host/plugin_descriptor_check.h"

#include <string>

#include <gtest/gtest.h>

#include "vilog/measurements/imu_sample.h"
#include "vilog/plugin.h"

namespace vilog::kernel {
namespace {

VilogPluginDescriptor goodDescriptor() {
  return makeDescriptor(static_cast<std::uint32_t>(PluginKind::kPolicy), "p", "1.0", "summary");
}

// The problem with `d`, or "" when accepted.
std::string problem(const VilogPluginDescriptor& d, std::size_t bytes = 0) {
  return descriptorProblem(d, bytes).value_or("");
}

TEST(PluginDescriptorCheck, AcceptsTheSdkRecordOfEveryKind) {
  for (PluginKind kind : {PluginKind::kSensor, PluginKind::kPolicy, PluginKind::kSource}) {
    const VilogPluginDescriptor d =
        makeDescriptor(static_cast<std::uint32_t>(kind), "name", "1.0", "summary");
    EXPECT_EQ(problem(d), "");
    EXPECT_EQ(problem(d, sizeof(VilogPluginDescriptor)), "");
  }
}

TEST(PluginDescriptorCheck, AcceptsAnOlderMinorAndNullStrings) {
  VilogPluginDescriptor d = goodDescriptor();
  d.version = nullptr;
  d.summary = nullptr;
  d.sdk_version = nullptr;
  EXPECT_EQ(problem(d), "");
  if (kAbiMinor > 0) {
    d.abi_minor = kAbiMinor - 1;
    EXPECT_EQ(problem(d), "");
  }
}

TEST(PluginDescriptorCheck, RefusesABadMagicBeforeAnythingElse) {
  VilogPluginDescriptor d = goodDescriptor();
  d.magic = 0x12345678u;
  d.abi_major = kAbiMajor + 3;  // not reached: the magic is checked first
  const std::string p = problem(d);
  EXPECT_NE(p.find("'magic'"), std::string::npos) << p;
  EXPECT_NE(p.find("0x12345678"), std::string::npos) << p;
  EXPECT_NE(p.find("0x474f4c56"), std::string::npos) << p;
}

TEST(PluginDescriptorCheck, RefusesAnotherMajorWithoutReadingTheRest) {
  VilogPluginDescriptor d = goodDescriptor();
  d.abi_major = kAbiMajor + 1;
  d.sizeof_imu_sample = 1;  // another major may lay the rest out differently: not looked at
  const std::string p = problem(d);
  EXPECT_NE(p.find("'abi_major'"), std::string::npos) << p;
  EXPECT_NE(p.find("is " + std::to_string(kAbiMajor + 1)), std::string::npos) << p;
  EXPECT_NE(p.find("kernel's is " + std::to_string(kAbiMajor)), std::string::npos) << p;
  EXPECT_EQ(p.find("sizeof"), std::string::npos) << p;
}

// An older major (a plugin built against SDK ABI 1 under an ABI 2 kernel) is told to rebuild;
// a newer one to update vilog. Both name the two majors.
TEST(PluginDescriptorCheck, SaysWhichMajorThePluginWasBuiltAgainstAndWhatToDo) {
  static_assert(kAbiMajor >= 2, "an older major exists");
  VilogPluginDescriptor d = goodDescriptor();
  d.abi_major = kAbiMajor - 1;
  const std::string older = problem(d);
  const std::string theirs = std::to_string(kAbiMajor - 1) + ".x";
  const std::string ours = std::to_string(kAbiMajor) + ".x";
  EXPECT_NE(older.find("'abi_major'"), std::string::npos) << older;
  EXPECT_NE(older.find("built against vilog SDK ABI " + theirs), std::string::npos) << older;
  EXPECT_NE(older.find("this vilog is ABI " + ours), std::string::npos) << older;
  EXPECT_NE(older.find(std::string("SDK ") + kSdkVersion), std::string::npos) << older;
  EXPECT_NE(older.find("rebuild the plugin against this SDK"), std::string::npos) << older;
  EXPECT_EQ(older.find("update vilog"), std::string::npos) << older;

  d.abi_major = kAbiMajor + 1;
  const std::string newer = problem(d);
  EXPECT_NE(newer.find("built against vilog SDK ABI " + std::to_string(kAbiMajor + 1) + ".x"),
            std::string::npos) << newer;
  EXPECT_NE(newer.find("newer than this vilog (ABI " + ours), std::string::npos) << newer;
  EXPECT_NE(newer.find("update vilog"), std::string::npos) << newer;
}

TEST(PluginDescriptorCheck, RefusesANewerMinor) {
  VilogPluginDescriptor d = goodDescriptor();
  d.abi_minor = kAbiMinor + 1;
  const std::string p = problem(d);
  EXPECT_NE(p.find("'abi_minor'"), std::string::npos) << p;
  EXPECT_NE(p.find("newer"), std::string::npos) << p;
}

// Every fingerprint field, altered alone, is refused under its own name.
TEST(PluginDescriptorCheck, RefusesEachMismatchedFingerprintFieldByName) {
  struct Case {
    const char* field;
    std::uint32_t VilogPluginDescriptor::*member;
  };
  const Case cases[] = {
      {"cxx11_abi", &VilogPluginDescriptor::cxx11_abi},
      {"eigen_max_static_align", &VilogPluginDescriptor::eigen_max_static_align},
      {"eigen_world_version", &VilogPluginDescriptor::eigen_world_version},
      {"sizeof_imu_sample", &VilogPluginDescriptor::sizeof_imu_sample},
      {"sizeof_feature_frame", &VilogPluginDescriptor::sizeof_feature_frame},
      {"sizeof_image", &VilogPluginDescriptor::sizeof_image},
      {"sizeof_point_cloud", &VilogPluginDescriptor::sizeof_point_cloud},
      {"sizeof_lidar_point", &VilogPluginDescriptor::sizeof_lidar_point},
      {"sizeof_gnss_fix", &VilogPluginDescriptor::sizeof_gnss_fix},
      {"sizeof_ground_truth", &VilogPluginDescriptor::sizeof_ground_truth},
      {"sizeof_measurement", &VilogPluginDescriptor::sizeof_measurement},
  };
  for (const Case& c : cases) {
    VilogPluginDescriptor d = goodDescriptor();
    const std::uint32_t kernel_value = d.*c.member;
    d.*c.member = kernel_value + 16;
    const std::string p = problem(d);
    EXPECT_NE(p.find("'" + std::string(c.field) + "'"), std::string::npos) << c.field << ": " << p;
    EXPECT_NE(p.find("is " + std::to_string(kernel_value + 16)), std::string::npos) << p;
    EXPECT_NE(p.find("kernel's is " + std::to_string(kernel_value)), std::string::npos) << p;
  }
}

TEST(PluginDescriptorCheck, TheKernelsImuSampleSizeIsWhatTheRecordCarries) {
  EXPECT_EQ(goodDescriptor().sizeof_imu_sample, sizeof(ImuSample));
}

TEST(PluginDescriptorCheck, RefusesAMissingOrEmptyName) {
  VilogPluginDescriptor d = goodDescriptor();
  d.name = "";
  EXPECT_NE(problem(d).find("'name'"), std::string::npos);
  EXPECT_NE(problem(d).find("empty"), std::string::npos);
  d.name = nullptr;
  EXPECT_NE(problem(d).find("'name'"), std::string::npos);
  EXPECT_NE(problem(d).find("missing"), std::string::npos);
}

TEST(PluginDescriptorCheck, RefusesAnUnknownKind) {
  for (std::uint32_t kind : {0u, 4u, 77u}) {
    VilogPluginDescriptor d = goodDescriptor();
    d.kind = kind;
    const std::string p = problem(d);
    EXPECT_NE(p.find("'kind'"), std::string::npos) << p;
    EXPECT_NE(p.find("is " + std::to_string(kind)), std::string::npos) << p;
  }
}

TEST(PluginDescriptorCheck, RefusesASymbolTooSmallForTheRecord) {
  const VilogPluginDescriptor d = goodDescriptor();
  EXPECT_NE(problem(d, 4).find("too small"), std::string::npos);
  EXPECT_NE(problem(d, kDescriptorStableBytes + 4).find("smaller than the ABI record"),
            std::string::npos);
}

}  // namespace
}  // namespace vilog::kernel
