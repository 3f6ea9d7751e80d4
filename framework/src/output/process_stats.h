#pragma once
#include <istream>
#include <optional>

namespace vilog::kernel {

/// The process's peak resident set size in MiB (2^20 bytes; summary.json's `peak_rss_mb`): the
/// `VmHWM` line of /proc/self/status (Linux; kB there are KiB), i.e. the high-water mark of the
/// whole process so far. nullopt where that file or line does not exist.
std::optional<double> peakRssMegabytes();

/// The VmHWM value of a /proc/<pid>/status text, in MiB; nullopt when the line is missing or
/// malformed.
std::optional<double> parsePeakRssMegabytes(std::istream& status);

}  // namespace vilog::kernel
