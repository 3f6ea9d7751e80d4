// Peak RSS from /proc/self/status.
#include "output/process_stats.h"

#include <gtest/gtest.h>

#include <sstream>
#include <vector>

namespace vilog::kernel {
namespace {

TEST(ProcessStats, ParsesVmHwm) {
  std::istringstream status(
      "Name:\tvilog\nVmPeak:\t  999999 kB\nVmHWM:\t   123456 kB\nVmRSS:\t    1000 kB\n");
  const auto mb = parsePeakRssMegabytes(status);
  ASSERT_TRUE(mb);
  EXPECT_DOUBLE_EQ(*mb, 123456.0 / 1024.0);
}

TEST(ProcessStats, MissingOrMalformedLine) {
  std::istringstream none("Name:\tvilog\nVmRSS:\t 1000 kB\n");
  EXPECT_FALSE(parsePeakRssMegabytes(none));
  std::istringstream malformed("VmHWM:\t lots\n");
  EXPECT_FALSE(parsePeakRssMegabytes(malformed));
}

TEST(ProcessStats, ThisProcessHasAPeakThatCoversWhatItTouched) {
  const auto before = peakRssMegabytes();
  ASSERT_TRUE(before);
  EXPECT_GT(*before, 0.0);
  // Touch 64 MiB: the high-water mark must cover it.
  std::vector<char> block(64u << 20, 1);
  for (std::size_t i = 0; i < block.size(); i += 4096) block[i] = static_cast<char>(i);
  const auto after = peakRssMegabytes();
  ASSERT_TRUE(after);
  EXPECT_GE(*after, 64.0);
  EXPECT_GE(*after, *before);
  EXPECT_NE(block[4096], 7);  // keep the block alive
}

}  // namespace
}  // namespace vilog::kernel
