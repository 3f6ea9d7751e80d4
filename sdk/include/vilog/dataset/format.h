#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "vilog/export.h"
#include "vilog/time.h"

namespace vilog::dataset {

/// The version of the data-set folder format that FolderWriter writes and FolderReader reads
/// (docs/dataset_format.md). A reader refuses any other version.
inline constexpr int kFormatVersion = 1;

/// The name of the index file of a data-set folder.
inline constexpr const char* kIndexFileName = "dataset.yaml";

/// The name of the ground-truth file of a data-set folder (TUM format).
inline constexpr const char* kGroundTruthFileName = "groundtruth.tum";

/// The kind of sensor a stream belongs to, as `dataset.yaml` spells it: imu, camera, lidar, gnss.
enum class SensorKind { kImu, kCamera, kLidar, kGnss };

/// "imu", "camera", "lidar", "gnss".
VILOG_API const char* toString(SensorKind kind);

/// The kind spelled `text`, or nothing for an unknown spelling.
VILOG_API std::optional<SensorKind> parseSensorKind(const std::string& text);

/// What the records of a stream file hold, as `dataset.yaml` spells it:
///   imu           ImuSample rows of a CSV file          (kind imu)
///   features      FeatureFrame records of a binary file (kind camera)
///   images        Image records of a binary file        (kind camera)
///   point_clouds  PointCloud records of a binary file   (kind lidar)
///   gnss          GnssFix rows of a CSV file            (kind gnss)
enum class StreamPayload { kImu, kFeatures, kImages, kPointClouds, kGnss };

/// "imu", "features", "images", "point_clouds", "gnss".
VILOG_API const char* toString(StreamPayload payload);

/// The payload spelled `text`, or nothing for an unknown spelling.
VILOG_API std::optional<StreamPayload> parseStreamPayload(const std::string& text);

/// Whether a stream of `kind` may hold `payload` (a camera holds features or images; every other
/// kind holds its one payload).
VILOG_API bool payloadFitsKind(StreamPayload payload, SensorKind kind);

/// A sensor a data set is written for: its name (the key of the config's `sensors:`) and kind.
struct SensorSpec {
  std::string name;
  SensorKind kind = SensorKind::kImu;
};

/// One stream of a data set as `dataset.yaml` lists it.
///   name         the sensor's name; measurements carry it as Measurement::sensor.
///   file         the stream file, relative to the folder.
///   count        the number of records (IMU samples, frames, clouds, fixes) in the file.
///   first_stamp, last_stamp  the stamps of the first and last record, ns; 0 when count is 0.
struct StreamInfo {
  std::string name;
  SensorKind kind = SensorKind::kImu;
  StreamPayload payload = StreamPayload::kImu;
  std::string file;
  std::uint64_t count = 0;
  Timestamp first_stamp = 0;
  Timestamp last_stamp = 0;
};

/// The content of `dataset.yaml`: the format version, the streams in their order (which breaks
/// ties between equal stamps of different streams), the ground truth if any, and free metadata
/// (whatever the writer of the data set recorded: scenario, seed, ...; never read by vilog).
struct DatasetIndex {
  int version = kFormatVersion;
  std::vector<StreamInfo> sensors;
  bool has_ground_truth = false;
  std::string ground_truth_file;
  std::uint64_t ground_truth_count = 0;
  YAML::Node metadata;
};

/// Reads and checks `<directory>/dataset.yaml`. Throws InputError naming the file for a missing
/// folder or file, invalid YAML, a missing or unknown key, another format version, an unknown
/// sensor kind or payload, a payload that does not fit its kind, or a duplicated sensor name.
VILOG_API DatasetIndex readIndex(const std::string& directory);

/// Writes `index` as `<directory>/dataset.yaml` (through a temporary file renamed into place, so
/// a reader never sees half an index). Throws InputError when the file cannot be written.
VILOG_API void writeIndex(const std::string& directory, const DatasetIndex& index);

}  // namespace vilog::dataset
