// A plugin library as vilog SDK 0.1.0 (plugin ABI 1.0) built it: its exported record is the
// ABI 1 VilogPluginDescriptor, written out here as that SDK declared it, so that this file
// keeps standing for a 1.x build whatever later majors do to the record. An ABI 2 kernel must
// refuse it on the record alone, naming the file and both ABI majors.
//
// Only the first three fields (magic, abi_major, abi_minor) keep their place across majors;
// the static_asserts below hold the current SDK to that. The rest is what a 1.x build on this
// platform wrote (the measurement structs did not change from ABI 1 to ABI 2); the kernel must
// not read it for another major anyway.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include <Eigen/Core>
#include <boost/config.hpp>
#include <boost/dll/alias.hpp>

#include "vilog/measurements/ground_truth.h"
#include "vilog/measurements/measurement.h"
#include "vilog/plugin_descriptor.h"

extern "C" {
/// VilogPluginDescriptor of vilog SDK 0.1.0 (ABI 1.0).
struct VilogPluginDescriptorAbi1 {
  std::uint32_t magic;
  std::uint32_t abi_major;
  std::uint32_t abi_minor;
  std::uint32_t kind;
  const char* name;
  const char* version;
  const char* summary;
  const char* sdk_version;
  std::uint32_t cxx11_abi;
  std::uint32_t eigen_max_static_align;
  std::uint32_t eigen_world_version;
  std::uint32_t sizeof_imu_sample;
  std::uint32_t sizeof_feature_frame;
  std::uint32_t sizeof_image;
  std::uint32_t sizeof_point_cloud;
  std::uint32_t sizeof_lidar_point;
  std::uint32_t sizeof_gnss_fix;
  std::uint32_t sizeof_ground_truth;
  std::uint32_t sizeof_measurement;
};
}

static_assert(offsetof(VilogPluginDescriptorAbi1, magic) == offsetof(VilogPluginDescriptor, magic));
static_assert(offsetof(VilogPluginDescriptorAbi1, abi_major) ==
              offsetof(VilogPluginDescriptor, abi_major));
static_assert(offsetof(VilogPluginDescriptorAbi1, abi_minor) ==
              offsetof(VilogPluginDescriptor, abi_minor));

extern "C" BOOST_SYMBOL_EXPORT const VilogPluginDescriptorAbi1 vilog_plugin_descriptor;
extern "C" const VilogPluginDescriptorAbi1 vilog_plugin_descriptor = {
    0x474f4c56u,  // "VLOG"
    1,            // abi_major: SDK 0.1
    0,            // abi_minor
    2,            // kind: policy
    "test_abi1",
    "1.0.0",
    "test plugin: a policy built against vilog SDK 0.1 (ABI 1)",
    "0.1.0",
#ifdef _GLIBCXX_USE_CXX11_ABI
    _GLIBCXX_USE_CXX11_ABI,
#else
    0,
#endif
    static_cast<std::uint32_t>(EIGEN_MAX_STATIC_ALIGN_BYTES),
    static_cast<std::uint32_t>(EIGEN_WORLD_VERSION * 100 + EIGEN_MAJOR_VERSION),
    sizeof(vilog::ImuSample),
    sizeof(vilog::FeatureFrame),
    sizeof(vilog::Image),
    sizeof(vilog::PointCloud),
    sizeof(vilog::LidarPoint),
    sizeof(vilog::GnssFix),
    sizeof(vilog::GroundTruthPose),
    sizeof(vilog::Measurement),
};

namespace vilog_test {

// A 1.x factory returns an object laid out by the ABI 1 interfaces; an ABI 2 kernel calling
// into it would fail later and elsewhere. The host refuses the library on its record before it
// looks the factory up, so this never runs; if it ever did, the test process dies here.
[[noreturn]] void createAbi1Plugin() {
  std::fputs("libvilog_test_abi1: an ABI 2 kernel called an ABI 1 plugin's factory\n", stderr);
  std::abort();
}

}  // namespace vilog_test

BOOST_DLL_ALIAS(vilog_test::createAbi1Plugin, vilog_create_plugin)
