// Exact decimal text for the data-set's CSV and TUM files: doubles in their shortest form that
// reads back to the same bits (std::to_chars / std::from_chars), integers in full.
#pragma once
#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace vilog::dataset::detail {

/// Appends the shortest decimal text of `value` that std::from_chars reads back to the same
/// bits (-0 stays "-0"; subnormals and values near DBL_MAX included).
inline void appendDouble(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

/// Appends an integer in decimal.
template <class Int>
inline void appendInt(std::string& out, Int value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

/// Parses the whole of `text` as a double ("nan" and "inf" are parsed: the caller rejects them
/// with a precise message). False when `text` is empty, has trailing characters or is out of
/// range.
inline bool parseDouble(std::string_view text, double& value) {
  if (text.empty()) return false;
  // from_chars does not take a leading '+'; writers of hand-made files may use one.
  if (text.front() == '+') text.remove_prefix(1);
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  return result.ec == std::errc() && result.ptr == text.data() + text.size();
}

/// Parses the whole of `text` as an integer of type Int. False when it is not one, has trailing
/// characters or does not fit.
template <class Int>
inline bool parseInt(std::string_view text, Int& value) {
  if (text.empty()) return false;
  if (text.front() == '+') text.remove_prefix(1);
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  return result.ec == std::errc() && result.ptr == text.data() + text.size();
}

/// Splits `line` at every `separator` into `fields` (views into `line`); surrounding spaces and
/// tabs of each field are trimmed. With separator ' ', runs of blanks count as one.
void splitFields(std::string_view line, char separator, std::vector<std::string_view>& fields);

}  // namespace vilog::dataset::detail
