#pragma once
#include <cstdint>
#include <random>
#include <string>

#include <Eigen/Core>

namespace vilog::sim {

/// SplitMix64 finaliser: a bijective 64-bit mix, used to derive independent seeds.
std::uint64_t splitMix64(std::uint64_t x);

/// The seed of the random stream `name` ("trajectory", "world", "imu0", ...) under the run seed:
/// SplitMix64(seed ⊕ SplitMix64(FNV-1a(name))). Streams with different names are independent, so
/// adding or removing a sensor changes no other stream.
std::uint64_t streamSeed(std::uint64_t seed, const std::string& name);

/// Counter-based draws: a uniform in [0, 1) (53 bits) that is a pure function of the stream seed
/// (streamSeed(seed, name)) and up to three counters, e.g. (frame, track id). A fault kind that
/// decides "is this observation faulty?" this way makes the same decision whatever else is
/// drawn, switched on or off, or how many observations a frame has: turning one kind off leaves
/// every other kind's entries alone.
double hashUniform(std::uint64_t stream_seed, std::uint64_t a, std::uint64_t b = 0, std::uint64_t c = 0);
/// A standard normal variate from two counter-based uniforms (Box–Muller, cosine branch).
double hashNormal(std::uint64_t stream_seed, std::uint64_t a, std::uint64_t b = 0, std::uint64_t c = 0);

/// A deterministic random stream: std::mt19937_64 (whose output sequence the C++ standard fixes)
/// with its own uniform and Box–Muller normal transforms, so that the numbers do not depend on
/// the standard library's implementation-defined distributions: the same seed gives the same
/// numbers on every platform.
class RandomStream {
 public:
  RandomStream(std::uint64_t seed, const std::string& name);

  /// Uniform in [0, 1) with 53 random bits.
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi);
  /// A standard normal variate (Box–Muller, the spare value kept for the next call).
  double normal();
  /// Three independent standard normal variates.
  Eigen::Vector3d normal3();
  /// True with probability p.
  bool bernoulli(double p);
  /// An integer in [0, n) (n > 0).
  std::uint64_t below(std::uint64_t n);

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace vilog::sim
