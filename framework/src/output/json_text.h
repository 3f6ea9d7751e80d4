#pragma once
#include <optional>
#include <string>
#include <vector>

namespace vilog::kernel {

/// JSON text pieces for summary.json (RFC 8259).

/// A JSON string literal: quotes, backslashes and control characters escaped; other bytes
/// (UTF-8) kept as they are.
std::string jsonString(const std::string& text);
/// A JSON number as shortest round-trip text (formatReal), or `null` when not finite.
std::string jsonNumber(double value);
/// jsonNumber of the value, or `null` when there is none.
std::string jsonNumber(const std::optional<double>& value);
/// A one-line array of numbers: "[0.1, 2, null]".
std::string jsonArray(const std::vector<double>& values);

/// A JSON object written member by member, in the order the members are added (summary.json has
/// a fixed key order), two spaces of indentation per level; an empty object is "{}".
class JsonObject {
 public:
  /// Adds a member whose value is JSON text already (a number, string literal, array, object).
  JsonObject& add(const std::string& key, const std::string& json_value);
  /// The object's text at nesting depth `depth` (its members indented by 2·(depth + 1)).
  std::string text(int depth = 0) const;

 private:
  std::vector<std::pair<std::string, std::string>> members_;
};

}  // namespace vilog::kernel
