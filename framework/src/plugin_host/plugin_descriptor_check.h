#pragma once
#include <cstddef>
#include <optional>
#include <string>

#include "vilog/plugin_descriptor.h"

namespace vilog::kernel {

/// The size of the part of VilogPluginDescriptor that keeps its place in every ABI major
/// (magic, abi_major, abi_minor).
inline constexpr std::size_t kDescriptorStableBytes = 3 * sizeof(std::uint32_t);

/// Why the kernel refuses a plugin's ABI record, or nothing when it accepts it. The record is
/// compared with the kernel's own (vilog::makeDescriptor as this kernel was compiled) field by
/// field, in this order, and the first problem is reported naming the field:
///   magic; abi_major (different); abi_minor (newer than the kernel's; older is fine);
///   cxx11_abi, eigen_max_static_align, eigen_world_version, each sizeof_* (different);
///   name (null or empty); kind (not sensor, policy or source).
/// Fields after abi_minor are read only when magic and abi_major match, since another major may
/// lay the record out differently. `symbol_bytes` is the size of the exported symbol when known
/// (0 = unknown): a symbol too small to hold the fields about to be read is refused first.
/// The message reads e.g. "field 'sizeof_imu_sample' of the ABI record is 999, the kernel's is
/// 128 (...)". For another major it says which SDK ABI the plugin was built against and what to
/// do: "... the plugin was built against vilog SDK ABI 1.x; this vilog is ABI 2.x, SDK 0.2.0:
/// rebuild the plugin against this SDK" (a newer major: update vilog, or rebuild the plugin).
std::optional<std::string> descriptorProblem(const VilogPluginDescriptor& descriptor,
                                             std::size_t symbol_bytes = 0);

}  // namespace vilog::kernel
