#include "pipeline/dataset_export.h"

#include <chrono>
#include <filesystem>
#include <vector>

#include "config/config_writer.h"
#include "plugin_host/plugin_call.h"
#include "vilog/dataset/folder_writer.h"
#include "vilog/errors.h"

namespace vilog::kernel {

ExportProgress exportDataset(RunAssembly& run, const std::string& dir,
                             const std::function<void(const ExportProgress&)>& progress) {
  std::vector<dataset::SensorSpec> specs;
  for (const SensorRequest& request : run.source_context.sensors) {
    const auto kind = dataset::parseSensorKind(request.plugin);
    if (!kind) {
      throw run.document.withLocation(ConfigError(
          "sensors." + request.name + ".plugin",
          "a data set holds imu, camera, lidar or gnss streams, got '" + request.plugin + "'"));
    }
    specs.push_back({request.name, *kind});
  }
  openSource(run);

  dataset::FolderWriter writer;
  writer.open(dir, specs);
  const auto span = run.source->timeSpan();
  const auto wall_start = std::chrono::steady_clock::now();
  auto last_report = wall_start;
  ExportProgress state;
  if (span) state.total_s = toSeconds(span->second - span->first);
  Measurement measurement;
  while (callPlugin("source", "next()", [&] { return run.source->next(measurement); })) {
    writer.write(measurement);
    ++state.measurements;
    if (span) state.data_s = toSeconds(stampOf(measurement.data) - span->first);
    const auto now = std::chrono::steady_clock::now();
    if (progress && now - last_report > std::chrono::seconds(2)) {
      last_report = now;
      state.wall_s = std::chrono::duration<double>(now - wall_start).count();
      progress(state);
    }
  }
  if (run.source->hasGroundTruth()) {
    writer.writeGroundTruth(callPlugin("source", "groundTruth()", [&] {
      return run.source->groundTruth();
    }));
  }
  callPlugin("source", "writeExtras()", [&] { run.source->writeExtras(dir); });
  writer.close();
  writeEffectiveConfig(run.effective, (std::filesystem::path(dir) / "config.yaml").string());
  state.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return state;
}

}  // namespace vilog::kernel
