#pragma once
#include <cstdint>

#include <Eigen/Core>

#include "vilog/measurements/ground_truth.h"
#include "vilog/measurements/measurement.h"
#include "vilog/version.h"

/// The plain C record every plugin library exports as `vilog_plugin_descriptor`. The loader
/// reads it with shared_library::get before it calls any function of the plugin, and refuses
/// the library, naming the file and the field, when a field does not match the kernel's.
///
/// The first three fields keep their place in every ABI major; the rest is checked only once
/// `abi_major` matches. Strings are static literals of the plugin.
extern "C" {
struct VilogPluginDescriptor {
  std::uint32_t magic;      ///< kVilogDescriptorMagic
  std::uint32_t abi_major;  ///< vilog::kAbiMajor of the SDK the plugin was built against
  std::uint32_t abi_minor;  ///< vilog::kAbiMinor of that SDK
  std::uint32_t kind;       ///< vilog::PluginKind
  const char* name;         ///< unique plugin name, as the config's `plugin:` names it
  const char* version;      ///< the plugin's own version
  const char* summary;      ///< one line for `vilog plugins`
  const char* sdk_version;  ///< vilog::kSdkVersion it was built with
  // Build fingerprint: a mismatch means the two sides disagree on layouts.
  std::uint32_t cxx11_abi;               ///< _GLIBCXX_USE_CXX11_ABI
  std::uint32_t eigen_max_static_align;  ///< EIGEN_MAX_STATIC_ALIGN_BYTES
  std::uint32_t eigen_world_version;     ///< EIGEN_WORLD_VERSION * 100 + EIGEN_MAJOR_VERSION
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

/// "VLOG" in little-endian ASCII.
inline constexpr std::uint32_t kVilogDescriptorMagic = 0x474f4c56u;

namespace vilog {

#ifdef _GLIBCXX_USE_CXX11_ABI
inline constexpr std::uint32_t kCxx11Abi = _GLIBCXX_USE_CXX11_ABI;
#else
inline constexpr std::uint32_t kCxx11Abi = 0;
#endif

/// The descriptor this translation unit would write: the reference the loader compares with.
constexpr VilogPluginDescriptor makeDescriptor(std::uint32_t kind, const char* name,
                                               const char* version, const char* summary) {
  return VilogPluginDescriptor{kVilogDescriptorMagic,
                               kAbiMajor,
                               kAbiMinor,
                               kind,
                               name,
                               version,
                               summary,
                               kSdkVersion,
                               kCxx11Abi,
                               static_cast<std::uint32_t>(EIGEN_MAX_STATIC_ALIGN_BYTES),
                               static_cast<std::uint32_t>(EIGEN_WORLD_VERSION * 100 +
                                                          EIGEN_MAJOR_VERSION),
                               sizeof(ImuSample),
                               sizeof(FeatureFrame),
                               sizeof(Image),
                               sizeof(PointCloud),
                               sizeof(LidarPoint),
                               sizeof(GnssFix),
                               sizeof(GroundTruthPose),
                               sizeof(Measurement)};
}

}  // namespace vilog
