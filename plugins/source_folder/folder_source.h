#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vilog/dataset/folder_reader.h"
#include "vilog/source_plugin.h"

namespace vilog::sources {

/// The `folder` source: replays a data-set folder (docs/dataset_format.md), as `vilog sim --out`
/// writes it, so that a run on the folder gives the same output bytes as the run on the live
/// simulator.
///
/// Parameters: `path` (required), the folder, relative to the folder of the top-level config
/// unless absolute. It serves the sensors the run's config names, by name: a sensor the run asks
/// for that the folder lacks is a ConfigError on `sensors.<name>`, and so is a sensor whose
/// plugin is one of the built-in kinds (imu, camera, lidar, gnss) but not the stream's kind.
/// Streams of the folder the run does not name are skipped (and their files closed). Equal
/// stamps of different streams come in the order of the run's `sensors:` — the order in which
/// the simulator yields them — which is the order of dataset.yaml when the data set was written
/// from the same config. Ground truth comes from the folder's groundtruth.tum when it has one;
/// timeSpan() from dataset.yaml's stamps of the served streams.
class FolderSource final : public SourcePlugin {
 public:
  ParamSchema parameters() const override;
  std::string exampleParameters() const override { return "{path: dataset}"; }
  void configure(const YAML::Node& params, const PluginContext& context) override;
  void open(const SourceContext& context) override;
  bool next(Measurement& out) override;
  std::optional<std::pair<Timestamp, Timestamp>> timeSpan() const override;
  bool hasGroundTruth() const override;
  std::vector<GroundTruthPose> groundTruth() const override;
  /// Copies the data set's other files (the simulator's truth.yaml and outlier list: everything
  /// but dataset.yaml, the stream files and the ground truth) into `directory`: a data set
  /// written from this source keeps them, and the conformance kit finds a fixture's truth there.
  void writeExtras(const std::string& directory) const override;

  /// The folder being read, resolved against the config's folder (empty before open()).
  const std::string& directory() const { return directory_; }

 private:
  std::string resolvePath(const std::string& config_dir) const;

  std::string path_;
  std::string config_dir_;
  std::string config_path_ = "source";
  const Logger* log_ = nullptr;
  std::string directory_;
  dataset::FolderReader reader_;
  bool open_ = false;
};

}  // namespace vilog::sources
