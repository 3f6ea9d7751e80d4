#pragma once
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "vilog/dataset/format.h"
#include "vilog/export.h"
#include "vilog/measurements/ground_truth.h"
#include "vilog/measurements/measurement.h"

namespace vilog::dataset {

/// Writes a data-set folder (docs/dataset_format.md): one file per sensor stream, the ground
/// truth, and `dataset.yaml` last. What it writes, FolderReader reads back bit for bit: stamps as
/// int64 ns, doubles in their shortest round-trip decimal form (CSV) or as IEEE-754 bytes
/// (binary), so that a run on the folder gives the same bytes as the run that produced it.
///
///   FolderWriter writer;
///   writer.open("out/urban", {{"imu0", SensorKind::kImu}, {"cam0", SensorKind::kCamera}});
///   for (...) writer.write(measurement);       // any interleaving of the streams
///   writer.writeGroundTruth(poses);            // optional
///   writer.close();                            // writes dataset.yaml
///
/// The order of `sensors` is kept in dataset.yaml; readers break ties between equal stamps of
/// different streams by it, so pass the sensors in the order the source yields ties (the order
/// of the config's `sensors:`). A folder without dataset.yaml is not a data set: if the writer is
/// destroyed without close() (e.g. after an exception), the stream files stay but no index is
/// written, and a stale index from an earlier run is removed by open().
class VILOG_API FolderWriter {
 public:
  FolderWriter();
  ~FolderWriter();
  FolderWriter(const FolderWriter&) = delete;
  FolderWriter& operator=(const FolderWriter&) = delete;

  /// Creates `directory` (and its parents) if needed, removes a stale dataset.yaml, and creates
  /// one file per sensor: `<name>.csv` (imu, gnss), `<name>.bin` (lidar), and for a camera
  /// `<name>.features.bin` or `<name>.images.bin`, chosen by its first measurement (features
  /// when it has none). Throws InputError when `directory` is an existing non-folder or cannot
  /// be created, a file cannot be opened, or a sensor name is empty, duplicated or not a safe
  /// file name (letters, digits, '_', '-', '.'; not starting with '.').
  void open(const std::string& directory, const std::vector<SensorSpec>& sensors);

  /// Free metadata recorded under `metadata:` in dataset.yaml (e.g. scenario, seed, duration).
  void setMetadata(const YAML::Node& metadata);

  /// Appends one measurement to its sensor's stream. Throws InputError, naming the sensor and
  /// stamp, for a sensor not given to open(), a payload that does not fit the sensor's kind (or
  /// a camera switching between features and images), a stamp before the stream's previous one,
  /// a non-finite value, or an Image whose data size is not step × height.
  void write(const Measurement& measurement);

  /// Writes `groundtruth.tum` (TUM: "t x y z qx qy qz qw", t in seconds with nine decimals) with
  /// the given IMU poses in the world frame. Throws InputError for a stamp before the previous
  /// one or a non-finite value. Calling it again replaces the file.
  void writeGroundTruth(const std::vector<GroundTruthPose>& poses);

  /// Flushes and closes every stream file, then writes dataset.yaml. Throws InputError when a
  /// file cannot be written. After close() the writer may be opened again.
  void close();

  /// Whether open() succeeded and close() has not been called yet.
  bool isOpen() const;

  /// The streams written so far (count and stamps up to date), in the order given to open().
  std::vector<StreamInfo> streams() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vilog::dataset
