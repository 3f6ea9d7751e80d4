#pragma once
#include <cstdint>
#include <string>

#include "vilog/time.h"

namespace vilog::kernel {

/// One line of a CSV table (RFC 4180): fields joined with ',', a field that holds ',', '"', a
/// line break or leading/trailing blanks is double-quoted with inner quotes doubled. Reals are
/// written by formatReal, stamps by formatSeconds (nine decimals).
class CsvRow {
 public:
  /// A text field, quoted when needed.
  CsvRow& text(const std::string& value);
  /// An integer field.
  CsvRow& integer(std::int64_t value);
  /// A real field (shortest round-trip text; "nan"/"inf" for non-finite values).
  CsvRow& real(double value);
  /// A time stamp in seconds with nine decimals.
  CsvRow& stamp(Timestamp t);
  /// An empty field.
  CsvRow& empty();
  /// The line with its terminating '\n'.
  std::string line() const { return line_ + '\n'; }

 private:
  void append(const std::string& field);
  std::string line_;
  bool first_ = true;
};

}  // namespace vilog::kernel
