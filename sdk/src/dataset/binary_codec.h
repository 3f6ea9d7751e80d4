// Little-endian encoding of the fixed-size fields of the data-set binary files, independent of
// the host's byte order (on little-endian hosts each call compiles to a plain load or store).
#pragma once
#include <cstdint>
#include <cstring>

namespace vilog::dataset::detail {

inline void putU16(unsigned char* p, std::uint16_t v) {
  p[0] = static_cast<unsigned char>(v);
  p[1] = static_cast<unsigned char>(v >> 8);
}

inline void putU32(unsigned char* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}

inline void putU64(unsigned char* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}

inline void putI32(unsigned char* p, std::int32_t v) { putU32(p, static_cast<std::uint32_t>(v)); }
inline void putI64(unsigned char* p, std::int64_t v) { putU64(p, static_cast<std::uint64_t>(v)); }

/// IEEE-754 binary32, bit for bit.
inline void putF32(unsigned char* p, float v) {
  std::uint32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  putU32(p, bits);
}

/// IEEE-754 binary64, bit for bit.
inline void putF64(unsigned char* p, double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  putU64(p, bits);
}

inline std::uint16_t getU16(const unsigned char* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}

inline std::uint32_t getU32(const unsigned char* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

inline std::uint64_t getU64(const unsigned char* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

inline std::int32_t getI32(const unsigned char* p) { return static_cast<std::int32_t>(getU32(p)); }
inline std::int64_t getI64(const unsigned char* p) { return static_cast<std::int64_t>(getU64(p)); }

inline float getF32(const unsigned char* p) {
  const std::uint32_t bits = getU32(p);
  float v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

inline double getF64(const unsigned char* p) {
  const std::uint64_t bits = getU64(p);
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

}  // namespace vilog::dataset::detail
