#include "config/config_writer.h"

#include <filesystem>
#include <fstream>

#include "vilog/errors.h"

namespace vilog::kernel {
namespace {

bool isStringTagged(const YAML::Node& node) {
  return node.Tag() == "!" || node.Tag() == "tag:yaml.org,2002:str";
}

bool isScalarOrNull(const YAML::Node& node) {
  return node.IsScalar() || node.IsNull() || !node.IsDefined();
}

void emitScalar(YAML::Emitter& out, const YAML::Node& node) {
  if (isStringTagged(node)) {
    out << YAML::DoubleQuoted << node.Scalar();
  } else {
    out << node.Scalar();
  }
}

void emitNode(YAML::Emitter& out, const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) {
    out << YAML::Null;
  } else if (node.IsScalar()) {
    emitScalar(out, node);
  } else if (node.IsSequence()) {
    bool flat = true;
    for (std::size_t i = 0; i < node.size(); ++i) flat = flat && isScalarOrNull(node[i]);
    out << (flat ? YAML::Flow : YAML::Block) << YAML::BeginSeq;
    for (std::size_t i = 0; i < node.size(); ++i) emitNode(out, node[i]);
    out << YAML::EndSeq;
  } else if (node.IsMap()) {
    out << (node.size() == 0 ? YAML::Flow : YAML::Block) << YAML::BeginMap;
    for (YAML::const_iterator it = node.begin(); it != node.end(); ++it) {
      out << YAML::Key;
      emitNode(out, it->first);
      out << YAML::Value;
      emitNode(out, it->second);
    }
    out << YAML::EndMap;
  }
}

}  // namespace

std::string emitConfig(const YAML::Node& root) {
  YAML::Emitter out;
  out.SetIndent(2);
  out.SetNullFormat(YAML::TildeNull);
  emitNode(out, root);
  std::string text = out.c_str();
  if (!text.empty() && text.back() != '\n') text += '\n';
  return text;
}

void writeEffectiveConfig(const YAML::Node& root, const std::string& path) {
  const std::string text = emitConfig(root);
  std::error_code error;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, error);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << "# The effective configuration of this run: includes merged, overrides applied, every\n"
         "# default filled in. `vilog run` accepts this file as it is.\n";
  out << text;
  out.close();
  if (!out) throw InputError("cannot write the effective config '" + path + "'");
}

}  // namespace vilog::kernel
