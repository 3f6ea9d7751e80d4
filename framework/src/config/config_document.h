#pragma once
#include <yaml-cpp/yaml.h>

#include <map>
#include <string>

#include "vilog/errors.h"

namespace vilog::kernel {

/// Where one key of a config came from: a file and its 1-based line (yaml-cpp's 0-based
/// `Mark().line` + 1), or a command-line override. For an override, `set_text` is the text as it
/// reads on the command line ("--set source.seed=7", or "--out DIR" for the run command's own
/// option) and `file`/`line` are empty/0.
struct KeyOrigin {
  std::string file;
  int line = 0;
  bool from_set = false;
  std::string set_text;
};

/// The origins of one document, by key path.
using KeyOrigins = std::map<std::string, KeyOrigin>;

/// "configs/x.yaml:12" for a key from a file, the command-line text for an override.
std::string formatKeyOrigin(const KeyOrigin& origin);

/// A loaded config: the merged tree (includes resolved, `include` keys gone, nulls that
/// override a base value removed, `--set` overrides applied) and the origin of every key path in
/// it, for error messages. Key paths are dotted, with "[i]" for sequence items ("a.b[1]"); the
/// root's own path is "". `main_file` is the top-level file as the user named it.
struct ConfigDocument {
  YAML::Node root;
  std::string main_file;
  KeyOrigins origins;

  /// The origin of the longest known prefix of `key_path` (a missing key is located at the map
  /// that lacks it), formatted by formatKeyOrigin; `main_file` when no prefix is known.
  std::string locate(const std::string& key_path) const;

  /// A copy of `error` with its location filled in from locate(error.keyPath()); an error that
  /// already names a location is returned unchanged.
  ConfigError withLocation(const ConfigError& error) const;

  /// The folder of `main_file` ("." when it has none): where plugins resolve relative paths.
  std::string configDir() const;
};

/// Records the origin of `node` (at `path`) and of every key and sequence item below it, from
/// the marks yaml-cpp left on the parsed nodes (line + 1), as coming from `file`. The origin of a
/// map entry is the line of its key.
void recordFileOrigins(const YAML::Node& node, const std::string& path, int line,
                       const std::string& file, KeyOrigins& origins);

/// Records `origin` for `path` and every key path below it in `node`.
void recordOrigins(const YAML::Node& node, const std::string& path, const KeyOrigin& origin,
                   KeyOrigins& origins);

/// Removes the origins of `prefix` and of everything below it.
void eraseOriginsWithin(KeyOrigins& origins, const std::string& prefix);

/// Copies the origins of `prefix` and of everything below it from `from` into `to`.
void copyOriginsWithin(const KeyOrigins& from, const std::string& prefix, KeyOrigins& to);

}  // namespace vilog::kernel
