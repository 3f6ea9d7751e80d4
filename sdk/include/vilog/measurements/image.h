#pragma once
#include <cstdint>
#include <vector>

#include "vilog/time.h"

namespace vilog {

/// A raw 8-bit image (mono or BGR), row-major with `step` bytes a row, at the camera clock.
/// The camera plugin's front end turns it into a FeatureFrame.
struct Image {
  Timestamp stamp = 0;
  int width = 0;
  int height = 0;
  int channels = 1;
  int step = 0;
  std::vector<std::uint8_t> data;
};

}  // namespace vilog
