#include "config/key_path.h"

namespace vilog::kernel {

std::string joinKeyPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string itemKeyPath(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

std::string parentKeyPath(const std::string& path) {
  if (path.empty()) return path;
  if (path.back() == ']') {
    const std::size_t open = path.rfind('[');
    if (open != std::string::npos) return path.substr(0, open);
  }
  const std::size_t dot = path.rfind('.');
  const std::size_t open = path.rfind('[');
  // "a[0].b" → "a[0]": the last separator wins, whichever it is.
  std::size_t cut = std::string::npos;
  if (dot != std::string::npos) cut = dot;
  if (open != std::string::npos && (cut == std::string::npos || open > cut)) cut = open;
  return cut == std::string::npos ? std::string() : path.substr(0, cut);
}

bool isWithinKeyPath(const std::string& path, const std::string& prefix) {
  if (prefix.empty()) return true;
  if (path.size() < prefix.size() || path.compare(0, prefix.size(), prefix) != 0) return false;
  if (path.size() == prefix.size()) return true;
  const char next = path[prefix.size()];
  return next == '.' || next == '[';
}

}  // namespace vilog::kernel
