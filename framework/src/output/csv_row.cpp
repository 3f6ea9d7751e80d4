#include "output/csv_row.h"

#include "output/number_text.h"

namespace vilog::kernel {

void CsvRow::append(const std::string& field) {
  if (!first_) line_ += ',';
  first_ = false;
  line_ += field;
}

CsvRow& CsvRow::text(const std::string& value) {
  const bool needs_quotes =
      value.find_first_of(",\"\r\n") != std::string::npos ||
      (!value.empty() && (value.front() == ' ' || value.back() == ' '));
  if (!needs_quotes) {
    append(value);
    return *this;
  }
  std::string quoted = "\"";
  for (const char c : value) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  append(quoted + '"');
  return *this;
}

CsvRow& CsvRow::integer(std::int64_t value) {
  append(std::to_string(value));
  return *this;
}

CsvRow& CsvRow::real(double value) {
  append(formatReal(value));
  return *this;
}

CsvRow& CsvRow::stamp(Timestamp t) {
  append(formatSeconds(t));
  return *this;
}

CsvRow& CsvRow::empty() {
  append(std::string());
  return *this;
}

}  // namespace vilog::kernel
