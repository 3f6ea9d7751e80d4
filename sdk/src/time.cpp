#include "vilog/time.h"

#include <cctype>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace vilog {

Timestamp fromSeconds(double seconds) {
  if (!std::isfinite(seconds) || std::fabs(seconds) > 9.2e9) {
    throw std::invalid_argument("time " + std::to_string(seconds) +
                                " s is not finite or out of the int64 nanosecond range");
  }
  return static_cast<Timestamp>(std::llround(seconds * 1e9));
}

std::string formatSeconds(Timestamp t) {
  const bool negative = t < 0;
  // Work on the magnitude as unsigned so that INT64_MIN has one too.
  const unsigned long long magnitude =
      negative ? 0ULL - static_cast<unsigned long long>(t) : static_cast<unsigned long long>(t);
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), "%s%llu.%09llu", negative ? "-" : "",
                magnitude / 1000000000ULL, magnitude % 1000000000ULL);
  return buffer;
}

Timestamp parseSeconds(const std::string& text) {
  const auto fail = [&text]() {
    return std::invalid_argument("'" + text + "' is not a time in seconds");
  };
  std::size_t i = 0;
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  std::size_t end = text.size();
  while (end > i && std::isspace(static_cast<unsigned char>(text[end - 1]))) --end;
  if (i == end) throw fail();

  // Exponent notation ("1.40372e+09", as some tools write) has no exact decimal reading here:
  // go through long double, which keeps ~19 significant digits.
  for (std::size_t k = i; k < end; ++k) {
    if (text[k] == 'e' || text[k] == 'E') {
      std::size_t used = 0;
      long double v = 0;
      try {
        v = std::stold(text.substr(i, end - i), &used);
      } catch (const std::exception&) {
        throw fail();
      }
      if (used != end - i || !std::isfinite(static_cast<double>(v)) || fabsl(v) > 9.2e9L) {
        throw fail();
      }
      return static_cast<Timestamp>(llroundl(v * 1000000000.0L));
    }
  }

  bool negative = false;
  if (text[i] == '+' || text[i] == '-') {
    negative = text[i] == '-';
    ++i;
  }
  long long whole = 0;
  long long frac = 0;
  int frac_digits = 0;
  bool any_digit = false;
  bool round_up = false;
  for (; i < end && std::isdigit(static_cast<unsigned char>(text[i])); ++i) {
    any_digit = true;
    if (whole > 9200000000LL) throw fail();
    whole = whole * 10 + (text[i] - '0');
  }
  if (i < end && text[i] == '.') {
    ++i;
    for (; i < end && std::isdigit(static_cast<unsigned char>(text[i])); ++i) {
      any_digit = true;
      if (frac_digits < 9) {
        frac = frac * 10 + (text[i] - '0');
        ++frac_digits;
      } else if (frac_digits == 9) {
        round_up = text[i] >= '5';
        ++frac_digits;
      }
    }
  }
  if (!any_digit || i != end || whole > 9200000000LL) throw fail();
  for (int k = std::min(frac_digits, 9); k < 9; ++k) frac *= 10;
  long long ns = whole * 1000000000LL + frac + (round_up ? 1 : 0);
  return negative ? -ns : ns;
}

}  // namespace vilog
