#pragma once
#include <yaml-cpp/yaml.h>

#include <string>

namespace vilog::kernel {

/// The YAML text of a config tree, deterministic: maps in block style in their insertion order,
/// sequences of scalars in flow style ("[4, 6]"), other sequences in block style, empty ones as
/// {} and []. Scalars keep their text exactly as read (so numbers round-trip bit for bit, and a
/// value written by a program as a double carries the 17 digits yaml-cpp gives it); a scalar
/// that was quoted (or tagged !!str) stays a double-quoted string, so '1.5' or 'null' do not
/// turn into a number or a null when read back; null is written `~`.
std::string emitConfig(const YAML::Node& root);

/// Writes emitConfig(root) to `path` (the run's `config.yaml`: the effective, merged config with
/// every default filled in), with a comment line on top, creating the parent folder if needed.
/// Throws vilog::InputError naming the file when it cannot be written.
void writeEffectiveConfig(const YAML::Node& root, const std::string& path);

}  // namespace vilog::kernel
