#include "parallel_chunks.h"

#include <atomic>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace vilog::lidar {
namespace {

// Every index is visited once, in chunks that depend on n and the chunk size only.
TEST(ParallelChunks, EveryIndexOnceInTheSameChunksOnAnyThreads) {
  for (int threads : {1, 2, 4, 0}) {
    std::vector<int> visits(1001, 0);
    std::vector<std::pair<std::size_t, std::size_t>> ranges(11);
    const std::size_t chunks = forEachChunk(visits.size(), 100, threads, [&](std::size_t c, std::size_t begin, std::size_t end) {
      ranges[c] = {begin, end};
      for (std::size_t i = begin; i < end; ++i) ++visits[i];
    });
    EXPECT_EQ(chunks, 11u);
    for (int v : visits) ASSERT_EQ(v, 1) << threads << " threads";
    for (std::size_t c = 0; c < chunks; ++c) {
      EXPECT_EQ(ranges[c].first, 100 * c);
      EXPECT_EQ(ranges[c].second, std::min<std::size_t>(1001, 100 * (c + 1)));
    }
  }
  EXPECT_EQ(forEachChunk(0, 10, 2, [](std::size_t, std::size_t, std::size_t) { FAIL(); }), 0u);
}

// A body's exception reaches the caller after every thread has stopped, on any thread count.
TEST(ParallelChunks, AnExceptionReachesTheCaller) {
  for (int threads : {1, 2, 4}) {
    std::atomic<int> ran{0};
    EXPECT_THROW(forEachChunk(64, 1, threads,
                              [&](std::size_t c, std::size_t, std::size_t) {
                                ++ran;
                                if (c == 3) throw std::runtime_error("chunk 3");
                              }),
                 std::runtime_error)
        << threads << " threads";
    EXPECT_GE(ran.load(), 4);
  }
}

TEST(ParallelChunks, ThreadsForZeroIsOneACore) {
  EXPECT_EQ(threadsFor(3), 3);
  EXPECT_GE(threadsFor(0), 1);
}

}  // namespace
}  // namespace vilog::lidar
