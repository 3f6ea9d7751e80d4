#pragma once
#include <cstdint>
#include <vector>

#include "vilog/elastic_policy.h"

namespace vilog::conformance {

/// One window as a policy sees it.
struct GeneratedWindow {
  PolicyWindow window;
  std::vector<FactorResidual> factors;
};

/// What the generator makes.
///   windows          how many windows (consecutive, overlapping like a sliding window's).
///   outlier_rate     share of factors whose D is inflated 10–200 times.
///   bad_frame_rate   share of (V or L, keyframe) groups where most factors are outliers.
struct FactorSetOptions {
  int windows = 12;
  double outlier_rate = 0.08;
  double bad_frame_rate = 0.15;
};

/// Random but reproducible (fixed `seed`) windows of factors: modalities I (dim 15, one per
/// keyframe but the oldest, sensor imu0), P (dim 15, on the oldest keyframe, most windows,
/// "kernel"), V (dim 2, 0–25 per keyframe from each of two cameras cam0 and cam1: two frames of
/// one letter), L (dim 1, 0–40, lidar0), G (dim 3, at most one, gnss0). Each V and L frame
/// carries the kernel's tallies (frame_all, frame_removed): about a third of them lost factors
/// in earlier windows. 3–12 keyframes a window, 1 s apart;
/// window i starts 10·i s after the first, so 12 windows cover about two minutes. D is a χ²
/// draw of the factor's dimension, with outliers (IMU and prior factors get outliers too, to
/// tempt a careless policy). Ids are unique within a window, increasing with gaps, in
/// (keyframe, modality) order.
std::vector<GeneratedWindow> generateFactorWindows(std::uint64_t seed,
                                                   const FactorSetOptions& options = {});

/// The same windows with about a fifth of the D values (of every modality) replaced by NaN,
/// +infinity or -infinity.
std::vector<GeneratedWindow> withNonFiniteResiduals(std::vector<GeneratedWindow> windows,
                                                    std::uint64_t seed);

/// The same window with its factors in a random (seeded) order.
GeneratedWindow shuffled(GeneratedWindow window, std::uint64_t seed);

}  // namespace vilog::conformance
