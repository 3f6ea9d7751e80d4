// Writes the records of one sensor stream into its file (stream_format.h), checking order and
// finiteness, and keeps the stream's count and first/last stamps for dataset.yaml.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "buffered_file.h"
#include "vilog/dataset/format.h"
#include "vilog/measurements/measurement.h"

namespace vilog::dataset::detail {

class StreamWriter {
 public:
  StreamWriter(std::string name, SensorKind kind) : name_(std::move(name)), kind_(kind) {}

  /// Creates `<directory>/<fileNameOf(name, payload)>` and writes its header.
  void open(const std::string& directory, StreamPayload payload);

  /// The payload a measurement of this sensor would be written as (for a camera: features or
  /// images, by its type). Throws InputError when the type does not fit the sensor's kind.
  StreamPayload payloadFor(const MeasurementData& data) const;

  /// Appends one record. Throws InputError (sensor and stamp named) for a wrong type, a stamp
  /// before the previous one, a non-finite value, or an inconsistent image.
  void write(const MeasurementData& data);

  /// Flushes and closes the file.
  void close() { file_.close(); }

  bool isOpen() const { return file_.isOpen(); }
  const std::string& name() const { return name_; }
  SensorKind kind() const { return kind_; }
  /// The stream as dataset.yaml lists it (payload and file valid once opened).
  StreamInfo info() const { return info_; }

 private:
  void writeImu(const ImuSample& m);
  void writeGnss(const GnssFix& m);
  void writeFeatures(const FeatureFrame& m);
  void writeImage(const Image& m);
  void writeCloud(const PointCloud& m);
  [[noreturn]] void fail(Timestamp stamp, const std::string& message) const;

  std::string name_;
  SensorKind kind_;
  StreamInfo info_;
  OutputFile file_;
  std::string line_;
  std::vector<unsigned char> bytes_;
};

}  // namespace vilog::dataset::detail
