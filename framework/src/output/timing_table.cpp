#include "output/timing_table.h"

#include "output/csv_row.h"

namespace vilog::kernel {

TimingTable::TimingTable(const std::string& path) : file_(path) {
  file_.append(CsvRow().text("window").text("newest_stamp").text("backend_ms").line());
}

void TimingTable::add(const WindowRecord& record) {
  file_.append(
      CsvRow().integer(record.index).stamp(record.newest_stamp).real(record.backend_ms).line());
}

}  // namespace vilog::kernel
