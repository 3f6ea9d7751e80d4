#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "output/output_file.h"
#include "output/window_record.h"

namespace vilog::kernel {

/// calibration.csv: one row per window,
///   window,newest_stamp,<report columns...>,calib_rank,calib_min_eigenvalue,extra
/// The report columns are the sensors' ReportValues of the FIRST window, in the order reported:
/// a one-value key gives one column named by the key ("cam0.dt_s"), an n-value key gives n
/// columns "key[0]" ... "key[n-1]" ("lidar0.T_b_l[0]" = p_x ... "[6]" = q_w). The header is
/// written with the first window and never changes, so the file can be streamed. In a later
/// window a header key that is missing leaves its cells empty; a key that is not in the header
/// (it appeared later, was reported twice, or changed its number of values) goes, losslessly,
/// into the last column `extra` as "key=v0 v1 ..." items joined with ';' (empty otherwise).
/// Stamps with nine decimals; values as shortest round-trip text ("nan" when not finite).
/// A run without any window gets the header without report columns.
class CalibrationTable {
 public:
  /// Opens (truncates) the file; throws vilog::InputError when it cannot.
  explicit CalibrationTable(const std::string& path);

  /// Queues the window's row (and the header, with the first window).
  void add(const WindowRecord& record);
  /// Writes what is queued.
  void flush() { file_.flush(); }
  /// Writes the header if no window came, flushes and closes.
  void close();

 private:
  struct Column {
    std::string key;
    std::size_t size = 0;
  };
  void writeHeader();

  OutputFile file_;
  bool header_written_ = false;
  std::vector<Column> columns_;
};

}  // namespace vilog::kernel
