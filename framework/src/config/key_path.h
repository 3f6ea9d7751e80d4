#pragma once
#include <cstddef>
#include <string>

namespace vilog::kernel {

// Dotted key paths as the config messages use them: "sensors.imu0.noise.gyro_sigma" for map
// keys, "estimator.lm_iterations[1]" for sequence items, "" for the document's root.

/// `parent` + "." + `key` ("" + "source" = "source").
std::string joinKeyPath(const std::string& parent, const std::string& key);

/// `parent` + "[index]".
std::string itemKeyPath(const std::string& parent, std::size_t index);

/// The path one level up ("a.b[2]" → "a.b", "a.b" → "a", "a" → ""). "" stays "".
std::string parentKeyPath(const std::string& path);

/// True when `path` is `prefix` or lies below it ("a.b.c" and "a.b[0]" are within "a.b";
/// "a.bc" is not). Every path is within "".
bool isWithinKeyPath(const std::string& path, const std::string& prefix);

}  // namespace vilog::kernel
