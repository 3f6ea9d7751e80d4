#pragma once
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "vilog/export.h"
#include "vilog/measurements/ground_truth.h"
#include "vilog/measurements/measurement.h"
#include "vilog/plugin.h"

namespace vilog {

/// A sensor the run's config names, as a source needs to know it: its name (the key of
/// `sensors:`), its plugin ("imu", "camera", "lidar", "gnss", ...), its topic (may be empty), and
/// its whole config node (what the estimator is told: intrinsics, rates, ...).
struct SensorRequest {
  std::string name;
  std::string plugin;
  std::string topic;
  YAML::Node config;
};

/// What a source is told when it opens.
struct SourceContext {
  std::vector<SensorRequest> sensors;
  /// The folder of the top-level config, for relative paths.
  std::string config_dir;
  const Logger* log = nullptr;
};

/// A data source: yields time-ordered measurements for the sensors the config names, and
/// optional ground truth. Ground truth never reaches the estimator.
class VILOG_API SourcePlugin : public Plugin {
 public:
  ~SourcePlugin() override;

  /// Prepares to yield the streams of `context.sensors` (and only those). Throws ConfigError
  /// for a sensor it cannot serve, InputError for missing or bad files.
  virtual void open(const SourceContext& context) = 0;

  /// The next measurement in non-decreasing stamp order; false at the end of the data.
  /// Throws InputError on truncated or malformed data, naming the file and position.
  virtual bool next(Measurement& out) = 0;

  /// The time span of the data, when known in advance (for progress reports).
  virtual std::optional<std::pair<Timestamp, Timestamp>> timeSpan() const { return std::nullopt; }

  /// Whether ground truth exists, and the trajectory (IMU poses in the world frame).
  virtual bool hasGroundTruth() const { return false; }
  virtual std::vector<GroundTruthPose> groundTruth() const { return {}; }

  /// Writes what a data-set folder needs beyond measurements and ground truth (e.g. the
  /// simulator's truth and outlier list) into `directory`. Default: nothing.
  virtual void writeExtras(const std::string& directory) const {}
};

}  // namespace vilog
