#include "output/json_text.h"

#include <cmath>
#include <cstdio>

#include "output/number_text.h"

namespace vilog::kernel {

std::string jsonString(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char escape[8];
          std::snprintf(escape, sizeof(escape), "\\u%04x", static_cast<unsigned>(c));
          out += escape;
        } else {
          out += c;
        }
    }
  }
  return out + '"';
}

std::string jsonNumber(double value) {
  return std::isfinite(value) ? formatReal(value) : std::string("null");
}

std::string jsonNumber(const std::optional<double>& value) {
  return value ? jsonNumber(*value) : std::string("null");
}

std::string jsonArray(const std::vector<double>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += ", ";
    out += jsonNumber(values[i]);
  }
  return out + ']';
}

JsonObject& JsonObject::add(const std::string& key, const std::string& json_value) {
  members_.emplace_back(key, json_value);
  return *this;
}

std::string JsonObject::text(int depth) const {
  if (members_.empty()) return "{}";
  const std::string indent(2 * static_cast<std::size_t>(depth + 1), ' ');
  std::string out = "{\n";
  for (std::size_t i = 0; i < members_.size(); ++i) {
    out += indent + jsonString(members_[i].first) + ": " + members_[i].second;
    out += i + 1 < members_.size() ? ",\n" : "\n";
  }
  out += std::string(2 * static_cast<std::size_t>(depth), ' ') + '}';
  return out;
}

}  // namespace vilog::kernel
