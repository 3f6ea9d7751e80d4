#include "plugin_host/plugin_descriptor_check.h"

#include <cstdio>
#include <string>

#include "vilog/plugin.h"
#include "vilog/version.h"

namespace vilog::kernel {
namespace {

std::string hex(std::uint32_t value) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08x", value);
  return text;
}

std::string mismatch(const char* field, std::uint32_t found, std::uint32_t kernel,
                     const char* why) {
  return "field '" + std::string(field) + "' of the ABI record is " + std::to_string(found) +
         ", the kernel's is " + std::to_string(kernel) + " (" + why + ")";
}

}  // namespace

std::optional<std::string> descriptorProblem(const VilogPluginDescriptor& d,
                                             std::size_t symbol_bytes) {
  // The kernel's own record: what this translation unit would write for a plugin.
  constexpr VilogPluginDescriptor kernel = makeDescriptor(0, "", "", "");

  if (symbol_bytes != 0 && symbol_bytes < kDescriptorStableBytes) {
    return "symbol 'vilog_plugin_descriptor' is " + std::to_string(symbol_bytes) +
           " bytes, too small for an ABI record: not a vilog plugin";
  }
  if (d.magic != kernel.magic) {
    return "field 'magic' of the ABI record is " + hex(d.magic) + ", expected " +
           hex(kernel.magic) + " ('VLOG'): not a vilog plugin descriptor";
  }
  if (d.abi_major != kernel.abi_major) {
    // Which SDK the plugin was built against and what to do about it; nothing past abi_minor is
    // read, since another major may lay the record out differently.
    const std::string head = "field 'abi_major' of the ABI record is " +
                             std::to_string(d.abi_major) + ", the kernel's is " +
                             std::to_string(kernel.abi_major) + ": the plugin was built against "
                             "vilog SDK ABI " + std::to_string(d.abi_major) + ".x";
    const std::string ours =
        "ABI " + std::to_string(kernel.abi_major) + ".x, SDK " + std::string(kSdkVersion);
    if (d.abi_major < kernel.abi_major) {
      return head + "; this vilog is " + ours + ": rebuild the plugin against this SDK";
    }
    return head + ", newer than this vilog (" + ours +
           "): update vilog, or rebuild the plugin against this SDK";
  }
  if (d.abi_minor > kernel.abi_minor) {
    return "field 'abi_minor' of the ABI record is " + std::to_string(d.abi_minor) +
           ", newer than the kernel's " + std::to_string(kernel.abi_minor) +
           " (built against a newer vilog SDK than this program: update vilog)";
  }
  if (symbol_bytes != 0 && symbol_bytes < sizeof(VilogPluginDescriptor)) {
    return "symbol 'vilog_plugin_descriptor' is " + std::to_string(symbol_bytes) +
           " bytes, smaller than the ABI record (" + std::to_string(sizeof(VilogPluginDescriptor)) +
           " bytes)";
  }

  struct Field {
    const char* name;
    std::uint32_t VilogPluginDescriptor::*member;
    const char* why;
  };
  static constexpr const char* kLayout =
      "the plugin was built with other SDK headers or compiler settings: rebuild it";
  static constexpr Field kFingerprint[] = {
      {"cxx11_abi", &VilogPluginDescriptor::cxx11_abi,
       "_GLIBCXX_USE_CXX11_ABI differs: std::string layouts disagree"},
      {"eigen_max_static_align", &VilogPluginDescriptor::eigen_max_static_align,
       "EIGEN_MAX_STATIC_ALIGN_BYTES differs: fixed-size Eigen members are laid out differently"},
      {"eigen_world_version", &VilogPluginDescriptor::eigen_world_version,
       "built against another Eigen version"},
      {"sizeof_imu_sample", &VilogPluginDescriptor::sizeof_imu_sample, kLayout},
      {"sizeof_feature_frame", &VilogPluginDescriptor::sizeof_feature_frame, kLayout},
      {"sizeof_image", &VilogPluginDescriptor::sizeof_image, kLayout},
      {"sizeof_point_cloud", &VilogPluginDescriptor::sizeof_point_cloud, kLayout},
      {"sizeof_lidar_point", &VilogPluginDescriptor::sizeof_lidar_point, kLayout},
      {"sizeof_gnss_fix", &VilogPluginDescriptor::sizeof_gnss_fix, kLayout},
      {"sizeof_ground_truth", &VilogPluginDescriptor::sizeof_ground_truth, kLayout},
      {"sizeof_measurement", &VilogPluginDescriptor::sizeof_measurement, kLayout},
  };
  for (const Field& field : kFingerprint) {
    if (d.*field.member != kernel.*field.member) {
      return mismatch(field.name, d.*field.member, kernel.*field.member, field.why);
    }
  }

  if (d.name == nullptr || d.name[0] == '\0') {
    return std::string("field 'name' of the ABI record is ") +
           (d.name == nullptr ? "missing (null)" : "empty") + ": a plugin needs a name";
  }
  switch (static_cast<PluginKind>(d.kind)) {
    case PluginKind::kSensor:
    case PluginKind::kPolicy:
    case PluginKind::kSource:
      break;
    default:
      return "field 'kind' of the ABI record is " + std::to_string(d.kind) +
             ", expected 1 (sensor), 2 (policy) or 3 (source)";
  }
  return std::nullopt;
}

}  // namespace vilog::kernel
