// Helpers of the data-set tests: a scratch folder per test, bitwise comparison of doubles and
// floats, random finite values spanning every magnitude, and small file surgery.
#pragma once
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "vilog/measurements/ground_truth.h"
#include "vilog/measurements/measurement.h"

namespace vilog::dataset::test {

/// A fresh empty folder named after the running test, removed when the object goes.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  const std::string& path() const { return path_; }
  /// path()/name.
  std::string file(const std::string& name) const;

 private:
  std::string path_;
};

/// The bits of a value, for exact comparison (NaN-safe, tells -0 from 0).
std::uint64_t bitsOf(double v);
std::uint32_t bitsOf(float v);

/// Random finite doubles/floats: uniform random bit patterns (so subnormal, tiny and huge
/// magnitudes of both signs appear), mixed with hand-picked specials.
class RandomValues {
 public:
  explicit RandomValues(std::uint64_t seed) : rng_(seed) {}
  double real();
  float single();
  std::uint64_t u64() { return rng_(); }

 private:
  std::mt19937_64 rng_;
  std::size_t special_ = 0;
};

/// The hand-picked doubles every round trip must keep: ±0, denorm_min, min, max, lowest,
/// 1e-300, 1e300, 0.1, π, 1/3, 2^53 + 1 ...
const std::vector<double>& specialDoubles();

std::string readText(const std::string& path);
void writeText(const std::string& path, const std::string& text);
/// Replaces line `number` (1-based) of a text file.
void replaceLine(const std::string& path, int number, const std::string& line);
/// Replaces the first occurrence of `from` in a text file; fails the test if it is absent.
void replaceFirst(const std::string& path, const std::string& from, const std::string& to);

/// The message of the exception `f` throws as E, or "" (and a test failure) if it throws none.
template <class E, class F>
std::string messageOf(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "<no exception>";
}

}  // namespace vilog::dataset::test
