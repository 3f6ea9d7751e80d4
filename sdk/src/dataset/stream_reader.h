// Reads the records of one sensor stream file back (stream_format.h), one at a time, checking
// the header, every field, the stamp order, and the record count and stamps of dataset.yaml.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "buffered_file.h"
#include "vilog/dataset/format.h"
#include "vilog/measurements/measurement.h"

namespace vilog::dataset::detail {

class StreamReader {
 public:
  /// Opens `<directory>/<info.file>` and checks its header. Throws InputError naming the file.
  void open(const std::string& directory, const StreamInfo& info);

  /// Reads the next record into `out`; false at the end of the file (after checking the count
  /// and last stamp against dataset.yaml). Throws InputError naming the file, the line or byte
  /// offset, and the stamp once it is known.
  bool read(MeasurementData& out);

  void close() { file_.close(); }
  const StreamInfo& info() const { return info_; }

 private:
  bool readCsvRecord(MeasurementData& out);
  bool readFeatures(MeasurementData& out);
  bool readImage(MeasurementData& out);
  bool readCloud(MeasurementData& out);
  /// Reads exactly `size` bytes for `what`, or throws a truncation error; false when the file
  /// ends exactly before them and `at_record_start`.
  bool readExact(void* out, std::size_t size, const char* what, bool at_record_start);
  /// Checks a record's stamp against the previous one and dataset.yaml's first stamp.
  void checkStamp(Timestamp stamp, const std::string& where);
  void checkEnd(const std::string& where);
  /// "<path>:<line>" for CSV files.
  std::string lineWhere() const;
  /// "<path>: byte offset <o> (<record> <k>[, stamp <s> ns])" for binary files.
  std::string byteWhere(std::uint64_t offset, bool with_stamp) const;

  StreamInfo info_;
  InputFile file_;
  std::string line_;
  std::vector<std::string_view> fields_;
  std::vector<unsigned char> bytes_;
  std::uint64_t line_number_ = 0;
  std::uint64_t records_ = 0;
  std::uint64_t record_offset_ = 0;
  Timestamp record_stamp_ = 0;
  bool have_stamp_ = false;
  Timestamp last_stamp_ = 0;
  bool ended_ = false;
};

}  // namespace vilog::dataset::detail
