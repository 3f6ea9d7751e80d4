#include "output/calibration_table.h"

#include <set>

#include "output/csv_row.h"
#include "output/number_text.h"

namespace vilog::kernel {

CalibrationTable::CalibrationTable(const std::string& path) : file_(path) {}

void CalibrationTable::writeHeader() {
  CsvRow header;
  header.text("window").text("newest_stamp");
  for (const Column& column : columns_) {
    if (column.size == 1) {
      header.text(column.key);
    } else {
      for (std::size_t i = 0; i < column.size; ++i) {
        header.text(column.key + "[" + std::to_string(i) + "]");
      }
    }
  }
  header.text("calib_rank").text("calib_min_eigenvalue").text("extra");
  file_.append(header.line());
  header_written_ = true;
}

void CalibrationTable::add(const WindowRecord& record) {
  if (!header_written_) {
    std::set<std::string> seen;
    for (const ReportValue& value : record.calibration) {
      // An empty value has no column; a repeated key goes into `extra`.
      if (value.values.empty() || !seen.insert(value.key).second) continue;
      columns_.push_back({value.key, value.values.size()});
    }
    writeHeader();
  }

  // Each header key takes the first report of that key with the header's number of values.
  std::vector<const ReportValue*> cells(columns_.size(), nullptr);
  std::string extra;
  for (const ReportValue& value : record.calibration) {
    bool placed = false;
    for (std::size_t c = 0; c < columns_.size() && !placed; ++c) {
      if (cells[c] == nullptr && columns_[c].key == value.key &&
          columns_[c].size == value.values.size()) {
        cells[c] = &value;
        placed = true;
      }
    }
    if (placed) continue;
    if (!extra.empty()) extra += ';';
    extra += value.key + '=';
    for (std::size_t i = 0; i < value.values.size(); ++i) {
      if (i > 0) extra += ' ';
      extra += formatReal(value.values[i]);
    }
  }

  CsvRow row;
  row.integer(record.index).stamp(record.newest_stamp);
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    for (std::size_t i = 0; i < columns_[c].size; ++i) {
      if (cells[c] != nullptr) {
        row.real(cells[c]->values[i]);
      } else {
        row.empty();
      }
    }
  }
  row.integer(record.calib_rank).real(record.calib_min_eigenvalue).text(extra);
  file_.append(row.line());
}

void CalibrationTable::close() {
  if (!header_written_) writeHeader();
  file_.close();
}

}  // namespace vilog::kernel
