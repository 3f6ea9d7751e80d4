#pragma once
#include <cstdint>

namespace vilog {

/// SDK release, as printed by `vilog plugins` and recorded in every plugin's ABI record.
inline constexpr const char* kSdkVersion = "0.1.0";

/// Plugin ABI version. The loader refuses a plugin built against a different major, or a newer
/// minor than the kernel's: a minor bump only adds (new virtual functions at the end of an
/// interface are not allowed; new interfaces and new free functions are).
inline constexpr std::uint32_t kAbiMajor = 1;
inline constexpr std::uint32_t kAbiMinor = 0;

}  // namespace vilog
