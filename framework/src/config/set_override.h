#pragma once
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "config/config_document.h"

namespace vilog::kernel {

/// One command-line override of a config key: `--set a.b.c=VALUE`.
///   keys      the path's segments ({"a", "b", "c"}).
///   value     VALUE parsed as YAML ("7" a number, "[1, 2]" a sequence, "" or "~" null).
///   text      how it reads on the command line ("--set a.b.c=VALUE"), shown as its location.
struct SetOverride {
  std::vector<std::string> keys;
  YAML::Node value;
  std::string text;
};

/// Parses the text after `--set` ("a.b.c=VALUE": split at the first '='). Throws ConfigError
/// (located at "--set TEXT") when there is no '=', the key is empty, a segment is empty or holds
/// whitespace or brackets (sequence items cannot be addressed: set the whole sequence), the key
/// starts with `include`, or VALUE is not valid YAML.
SetOverride parseSetOverride(const std::string& text);

/// Applies `override` to `document` (after includes are merged): creates the maps on the way
/// as needed (a missing or null key becomes a map), replaces the value at the end, and records
/// the override as the origin of everything it wrote. A null value removes the key if it exists
/// (as a null in an including file does) and sets null otherwise. Throws ConfigError when the
/// path goes through a scalar or a sequence.
void applySetOverride(const SetOverride& override, ConfigDocument& document);

}  // namespace vilog::kernel
