#pragma once
#include <string>

#include "output/output_file.h"
#include "output/window_record.h"

namespace vilog::kernel {

/// timing.csv: `window,newest_stamp,backend_ms`, one row per window; the header is written at
/// once. backend_ms as shortest round-trip text. (Wall-clock figures: the one file of the folder
/// that differs between two runs of the same input.)
class TimingTable {
 public:
  /// Opens (truncates) the file and queues the header; throws vilog::InputError when it cannot.
  explicit TimingTable(const std::string& path);
  /// Queues the window's row.
  void add(const WindowRecord& record);
  /// Writes what is queued.
  void flush() { file_.flush(); }
  /// Flushes and closes.
  void close() { file_.close(); }

 private:
  OutputFile file_;
};

}  // namespace vilog::kernel
