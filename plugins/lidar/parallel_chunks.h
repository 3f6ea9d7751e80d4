#pragma once
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace vilog::lidar {

/// Threads to use for `requested` (0: one a core, as std::thread::hardware_concurrency says).
inline int threadsFor(int requested) {
  if (requested > 0) return requested;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

/// Runs body(chunk, begin, end) over [0, n) split into contiguous chunks of `per_chunk`, on up
/// to `threads` threads (0: one a core; the caller's thread is one of them), each taking the next
/// chunk left. The split depends only on n and per_chunk, never on the threads: a body that
/// writes chunk c's results to slot c, joined in chunk order, gives the serial result on any
/// machine. One chunk, or threads == 1: serial, in the caller's thread. The threads live for the
/// call only (no pool waits between calls, nothing spins). The first exception a body throws is
/// rethrown here once every thread has stopped. The bodies may only read shared state besides
/// their own slots. Returns the number of chunks.
template <class Body>
std::size_t forEachChunk(std::size_t n, std::size_t per_chunk, int threads, Body&& body) {
  per_chunk = std::max<std::size_t>(1, per_chunk);
  const std::size_t chunks = (n + per_chunk - 1) / per_chunk;
  const std::size_t workers = std::min<std::size_t>(chunks, static_cast<std::size_t>(threadsFor(threads)));
  auto run_chunk = [&](std::size_t c) {
    const std::size_t begin = c * per_chunk;
    body(c, begin, std::min(n, begin + per_chunk));
  };
  if (workers <= 1) {
    for (std::size_t c = 0; c < chunks; ++c) run_chunk(c);
    return chunks;
  }
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
    try {
      for (std::size_t c = next++; c < chunks; c = next++) run_chunk(c);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next = chunks;  // the others stop after their chunk
    }
  };
  std::vector<std::thread> helpers;
  helpers.reserve(workers - 1);
  for (std::size_t w = 1; w < workers; ++w) {
    try {
      helpers.emplace_back(work);
    } catch (const std::system_error&) {
      break;  // no thread to be had: fewer do the chunks
    }
  }
  work();
  for (std::thread& t : helpers) t.join();
  if (error) std::rethrow_exception(error);
  return chunks;
}

}  // namespace vilog::lidar
