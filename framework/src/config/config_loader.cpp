#include "config/config_loader.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include "config/config_merge.h"
#include "config/key_path.h"
#include "config/set_override.h"
#include "config/yaml_access.h"

namespace vilog::kernel {
namespace {

namespace fs = std::filesystem;

// The files being loaded, outermost first: their canonical paths (to find cycles) and their
// paths as messages show them.
struct IncludeChain {
  std::vector<std::string> canonical;
  std::vector<std::string> shown;
};

std::string canonicalPath(const fs::path& path) {
  std::error_code error;
  const fs::path canonical = fs::weakly_canonical(fs::absolute(path), error);
  return error ? fs::absolute(path).lexically_normal().string() : canonical.string();
}

std::string at(const std::string& file, int line) { return file + ":" + std::to_string(line); }

// Reads and parses one file; its single document must be a map (an empty file is an empty map).
YAML::Node parseFile(const std::string& file) {
  std::error_code error;
  if (!fs::exists(file, error)) throw ConfigError("", "config file not found", file);
  if (!fs::is_regular_file(file, error)) throw ConfigError("", "not a regular file", file);
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) throw ConfigError("", "cannot read the file", file);
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(text.str());
  } catch (const YAML::Exception& e) {
    throw ConfigError(
        "", "invalid YAML: " + e.msg + " (column " + std::to_string(e.mark.column + 1) + ")",
        at(file, e.mark.line + 1));
  }
  if (documents.size() > 1) {
    throw ConfigError("",
                      "expected one YAML document, found " + std::to_string(documents.size()) +
                          " (a '---' separator?)",
                      at(file, documents[1].Mark().line + 1));
  }
  if (documents.empty() || documents[0].IsNull()) return YAML::Node(YAML::NodeType::Map);
  if (!documents[0].IsMap()) {
    throw ConfigError("", "expected a map at the top level, got " + describeNode(documents[0]),
                      at(file, documents[0].Mark().line + 1));
  }
  return documents[0];
}

// Every key at every depth must be a non-empty scalar, unique within its map.
void checkKeys(const YAML::Node& node, const std::string& path, const std::string& file) {
  if (node.IsMap()) {
    std::map<std::string, int> first_line;
    for (YAML::const_iterator it = node.begin(); it != node.end(); ++it) {
      const int line = it->first.Mark().line + 1;
      if (!it->first.IsScalar() || it->first.Scalar().empty()) {
        throw ConfigError(path,
                          "expected every key to be a plain name, got " +
                              (it->first.IsScalar() ? std::string("an empty key")
                                                    : describeNode(it->first) + " as a key"),
                          at(file, line));
      }
      const std::string& key = it->first.Scalar();
      const std::string key_path = joinKeyPath(path, key);
      const auto [seen, inserted] = first_line.emplace(key, line);
      if (!inserted) {
        throw ConfigError(key_path,
                          "duplicated key: first at line " + std::to_string(seen->second) +
                              ", again at line " + std::to_string(line),
                          at(file, line));
      }
      checkKeys(it->second, key_path, file);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) checkKeys(node[i], itemKeyPath(path, i), file);
  }
}

// The files an `include` value names, each with the line it was named on.
std::vector<std::pair<std::string, int>> includedNames(const YAML::Node& root,
                                                       const std::string& file) {
  std::vector<std::pair<std::string, int>> names;
  int include_line = 1;
  YAML::Node value;
  for (YAML::const_iterator it = root.begin(); it != root.end(); ++it) {
    if (it->first.Scalar() == "include") {
      include_line = it->first.Mark().line + 1;
      value = it->second;
    }
  }
  const std::string kExpected = "expected a file name or a sequence of file names, got ";
  if (value.IsNull()) return names;
  if (value.IsScalar()) {
    if (value.Scalar().empty())
      throw ConfigError("include", kExpected + "''", at(file, include_line));
    names.emplace_back(value.Scalar(), include_line);
  } else if (value.IsSequence()) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      const int line = value[i].Mark().line + 1;
      if (!value[i].IsScalar() || value[i].Scalar().empty()) {
        throw ConfigError(itemKeyPath("include", i),
                          "expected a file name, got " + describeNode(value[i]), at(file, line));
      }
      names.emplace_back(value[i].Scalar(), line);
    }
  } else {
    throw ConfigError("include", kExpected + describeNode(value), at(file, include_line));
  }
  return names;
}

// Loads `file` (named as messages show it) with its includes merged in.
ConfigDocument loadFileDocument(const fs::path& file, IncludeChain& chain) {
  const std::string shown = file.string();
  const YAML::Node root = parseFile(shown);
  checkKeys(root, "", shown);

  ConfigDocument own;
  own.main_file = shown;
  recordFileOrigins(root, "", 1, shown, own.origins);
  if (!hasChild(root, "include")) {
    own.root = YAML::Clone(root);
    return own;
  }
  own.root = withoutChild(root, "include");
  eraseOriginsWithin(own.origins, "include");

  ConfigDocument base;
  base.root = YAML::Node(YAML::NodeType::Map);
  base.main_file = shown;
  for (const auto& [name, line] : includedNames(root, shown)) {
    const fs::path named(name);
    const fs::path included =
        named.is_absolute() ? named : (file.parent_path() / named).lexically_normal();
    std::error_code error;
    if (!fs::exists(included, error)) {
      throw ConfigError(
          "include",
          "included file '" + name + "' not found (looked for '" + included.string() + "')",
          at(shown, line));
    }
    if (!fs::is_regular_file(included, error)) {
      throw ConfigError("include", "included '" + name + "' is not a regular file",
                        at(shown, line));
    }
    const std::string canonical = canonicalPath(included);
    const auto repeated = std::find(chain.canonical.begin(), chain.canonical.end(), canonical);
    if (repeated != chain.canonical.end()) {
      std::string cycle;
      for (auto i = static_cast<std::size_t>(repeated - chain.canonical.begin());
           i < chain.shown.size(); ++i) {
        cycle += chain.shown[i] + " -> ";
      }
      cycle += included.string();
      throw ConfigError("include", "include cycle: " + cycle, at(shown, line));
    }
    chain.canonical.push_back(canonical);
    chain.shown.push_back(included.string());
    const ConfigDocument included_document = loadFileDocument(included, chain);
    chain.canonical.pop_back();
    chain.shown.pop_back();
    base = mergeConfigDocuments(base, included_document);
  }
  return mergeConfigDocuments(base, own);
}

}  // namespace

ConfigDocument loadConfig(const std::string& path, const std::vector<std::string>& set_overrides) {
  IncludeChain chain;
  chain.canonical.push_back(canonicalPath(path));
  chain.shown.push_back(path);
  ConfigDocument document = loadFileDocument(fs::path(path), chain);
  document.main_file = path;
  for (const std::string& text : set_overrides) {
    applySetOverride(parseSetOverride(text), document);
  }
  return document;
}

}  // namespace vilog::kernel
