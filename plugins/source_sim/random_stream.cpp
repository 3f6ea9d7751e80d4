#include "random_stream.h"

#include <cmath>

namespace vilog::sim {

std::uint64_t splitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

std::uint64_t streamSeed(std::uint64_t seed, const std::string& name) {
  std::uint64_t h = 0xCBF29CE484222325ULL;  // FNV-1a 64
  for (unsigned char c : name) {
    h ^= c;
    h *= 0x100000001B3ULL;
  }
  return splitMix64(seed ^ splitMix64(h));
}

double hashUniform(std::uint64_t stream_seed, std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  const std::uint64_t x = splitMix64(stream_seed ^ splitMix64(a ^ splitMix64(b ^ splitMix64(c))));
  return static_cast<double>(x >> 11) * (1.0 / 9007199254740992.0);
}

double hashNormal(std::uint64_t stream_seed, std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  // Two decorrelated uniforms: the second with the counters' last slot marked.
  const double u1 = 1.0 - hashUniform(stream_seed, a, b, c);  // (0, 1]
  const double u2 = hashUniform(stream_seed, a, b, c ^ 0x8000000000000000ULL);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

RandomStream::RandomStream(std::uint64_t seed, const std::string& name)
    : engine_(streamSeed(seed, name)) {}

double RandomStream::uniform() {
  return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0);
}

double RandomStream::uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

double RandomStream::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u1 = uniform();
  while (u1 <= 0.0) u1 = uniform();
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double a = 2.0 * M_PI * u2;
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

Eigen::Vector3d RandomStream::normal3() {
  const double x = normal();
  const double y = normal();
  const double z = normal();
  return Eigen::Vector3d(x, y, z);
}

bool RandomStream::bernoulli(double p) { return uniform() < p; }

std::uint64_t RandomStream::below(std::uint64_t n) {
  return static_cast<std::uint64_t>(uniform() * static_cast<double>(n)) % n;
}

}  // namespace vilog::sim
