#pragma once
#include <cstdint>

namespace vilog {

/// Keyframes are numbered 0, 1, 2, ... in creation order; the number is never reused.
using KeyframeId = std::int64_t;
inline constexpr KeyframeId kNoKeyframe = -1;

/// Factors get an id from the kernel when they are added; stable for the factor's life.
using FactorId = std::uint64_t;

/// The modality of a factor, one letter: the topology of a window is the string of the letters
/// of its active modalities (e.g. "LVIG"). Plugins may define letters of their own.
using Modality = char;
namespace modality {
inline constexpr Modality kImu = 'I';
inline constexpr Modality kVisual = 'V';
inline constexpr Modality kLidar = 'L';
inline constexpr Modality kGnss = 'G';
/// The marginalisation prior and other priors: never culled.
inline constexpr Modality kPrior = 'P';
}  // namespace modality

}  // namespace vilog
