#pragma once
#include <string>
#include <vector>

#include "config/config_document.h"

namespace vilog::kernel {

/// Loads a run config: reads `path`, resolves its includes and applies the `--set` overrides
/// (the texts after `--set`, "a.b.c=VALUE", applied in order after every include is merged).
///
/// `include: FILE` or `include: [FILE, ...]` at the top level of any file names files relative
/// to that file's folder (absolute paths as they are); each is loaded the same way (includes
/// nest), the list merged in order (a later file wins), then the including file merged over the
/// result by mergeConfigDocuments (the including file wins; a null removes a base key at any
/// depth). `include` keys appear only at the top level and are gone from the result. Messages
/// name included files by the path joined from the including file's folder ("configs/suites/
/// a.yaml"), so they read relative to where `vilog` was started.
///
/// Throws ConfigError, with the file and 1-based line, when: a file cannot be read; it is not
/// valid YAML (the parser's message and line); it holds more than one document; its top level is
/// not a map (an empty file is an empty map); a key is not a plain scalar; a key appears twice
/// in one map at any depth (naming both lines — yaml-cpp 0.7 keeps both entries and lookups find
/// the first, so this is checked on the parsed tree); `include` is not a file name or a list of
/// them; an included file does not exist (at the `include` line of the including file); the
/// includes form a cycle (the chain of files); a `--set` is malformed or goes through a non-map.
ConfigDocument loadConfig(const std::string& path, const std::vector<std::string>& set_overrides);

}  // namespace vilog::kernel
