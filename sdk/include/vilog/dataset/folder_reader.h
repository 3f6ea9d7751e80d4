#pragma once
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vilog/dataset/format.h"
#include "vilog/export.h"
#include "vilog/measurements/ground_truth.h"
#include "vilog/measurements/measurement.h"

namespace vilog::dataset {

/// Reads a data-set folder (docs/dataset_format.md) back as one time-ordered measurement stream.
///
///   FolderReader reader;
///   reader.open("out/urban");
///   reader.select({"imu0", "gnss0"});          // optional: a subset, in tie-breaking order
///   Measurement m;
///   while (reader.next(m)) { ... }
///
/// All (selected) streams are merged in non-decreasing stamp order; equal stamps of different
/// streams come in the order of the streams (dataset.yaml's, or the one given to select()), and
/// equal stamps within a stream in file order. Files are streamed: at most one record of each
/// stream is held at a time, whatever the size of the LiDAR file. Every error is an InputError
/// naming the file and the line (CSV) or byte offset (binary) and, once known, the stamp.
class VILOG_API FolderReader {
 public:
  FolderReader();
  ~FolderReader();
  FolderReader(const FolderReader&) = delete;
  FolderReader& operator=(const FolderReader&) = delete;

  /// Reads dataset.yaml (see readIndex() for what it checks), opens every stream file and checks
  /// its header, and reads the ground truth if the index lists it. Throws InputError naming the
  /// file for a missing folder, index or stream file, a bad version, an unknown kind, a bad
  /// header, or a malformed ground-truth line.
  void open(const std::string& directory);

  /// Keeps only the streams named, in the order given (which then breaks ties), and closes the
  /// others. Call it after open() and before the first next(). Throws std::invalid_argument for
  /// a name the data set does not have (check sensors() first) or a name given twice.
  void select(const std::vector<std::string>& names);

  /// Every stream of the data set, in dataset.yaml's order (whatever select() kept).
  const std::vector<StreamInfo>& sensors() const;

  /// The stream named `name`, or nullptr.
  const StreamInfo* findSensor(const std::string& name) const;

  /// The next measurement of the merged streams; false at the end of all of them. Throws
  /// InputError for a truncated file, a malformed line or record, a non-finite value, a stamp
  /// before the stream's previous one, or a stream whose record count or first/last stamp
  /// disagrees with dataset.yaml.
  bool next(Measurement& out);

  /// The earliest first stamp and latest last stamp of the selected streams (from dataset.yaml),
  /// or nothing when they hold no records.
  std::optional<std::pair<Timestamp, Timestamp>> timeSpan() const;

  /// Whether the data set has ground truth, and the poses (T_w_b at the IMU clock).
  bool hasGroundTruth() const;
  const std::vector<GroundTruthPose>& groundTruth() const;

  /// The whole index as read from dataset.yaml (metadata included).
  const DatasetIndex& index() const;

  /// The folder given to open().
  const std::string& directory() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vilog::dataset
