// `vilog sim --out DIR` followed by `source: {plugin: folder, path: DIR}` must give the estimator
// exactly what the live simulator gives it: the same measurements, bit for bit, in the same
// order, and the same ground truth.
#include "pipeline/dataset_export.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "pipeline/run_assembly.h"
#include "pipeline_test_util.h"
#include "plugin_host/plugin_call.h"
#include "vilog/conformance/stream_digest.h"
#include "vilog/errors.h"

namespace vilog::kernel {
namespace {

using testing::ScratchDir;

// Four sensors over the end of the static start and the first metres of motion; a small
// LiDAR so that the test stays quick. The camera and the LiDAR get the calibration their
// plugins require.
constexpr const char* kSensors =
    "sensors:\n"
    "  imu0: {plugin: imu}\n"
    "  cam0: {plugin: camera, intrinsics: {fx: 1064.895, fy: 1065.2546, cx: 801.4049, cy: 624.6878,"
    " width: 1600, height: 1200}, T_b_c: {p: [0.09, -0.2, -0.054], q: [0.5, 0.5, 0.5, 0.5]}}\n"
    "  lidar0: {plugin: lidar, T_b_l: {p: [0.042, -0.018, -0.063]}}\n"
    "  gnss0: {plugin: gnss}\n";

std::string simConfig() {
  return std::string("source: {plugin: sim, scenario: urban, duration_s: 34, seed: 5, "
                     "lidar: {beams: 4, columns: 128}}\n") +
         kSensors;
}

conformance::StreamDigest digestOf(RunAssembly& run) {
  conformance::StreamDigest digest;
  Measurement m;
  while (run.source->next(m)) digest.add(m);
  for (const GroundTruthPose& pose : run.source->groundTruth()) digest.add(pose);
  return digest;
}

TEST(DatasetExport, FolderReadsBackExactlyWhatTheSimulatorYields) {
  ScratchDir dir("export_roundtrip");
  const std::string sim_config = dir.write("sim.yaml", simConfig());
  const std::string data = (dir.path() / "data").string();

  RunAssembly writer_run = assembleRun(sim_config, {}, data, AssemblyScope::kSourceOnly);
  const ExportProgress written = exportDataset(writer_run, data, {});
  EXPECT_GT(written.measurements, 34u * 200u);
  for (const char* file : {"dataset.yaml", "groundtruth.tum", "truth.yaml", "config.yaml"}) {
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(data) / file)) << file;
  }

  RunAssembly live = assembleRun(sim_config, {}, "", AssemblyScope::kSourceOnly);
  openSource(live);
  const conformance::StreamDigest live_digest = digestOf(live);

  const std::string folder_config =
      dir.write("folder.yaml", "source: {plugin: folder, path: data}\n" + std::string(kSensors));
  RunAssembly replay = assembleRun(folder_config, {}, "", AssemblyScope::kSourceOnly);
  openSource(replay);
  const conformance::StreamDigest replay_digest = digestOf(replay);

  EXPECT_EQ(live_digest.count(), replay_digest.count());
  EXPECT_EQ(live_digest.value(), replay_digest.value());
}

// Rendered images (source.camera.output: images) are the data set's `images` payload, and the
// folder source yields them back bit for bit; the per-frame truth is written beside them and
// copied along; source.start_s starts the data set there.
TEST(DatasetExport, RenderedImagesGoThroughTheFolderSource) {
  ScratchDir dir("export_images");
  const std::string sim_config = dir.write(
      "sim.yaml",
      std::string("source: {plugin: sim, scenario: urban, duration_s: 31.5, start_s: 30, seed: 5, "
                  "lidar: {beams: 4, columns: 128}, camera: {output: images}, truth: {cam0: {intrinsics: "
                  "{fx: 120, fy: 120, cx: 79.5, cy: 59.5, width: 160, height: 120, distortion: [-0.2, 0.05, 0, 0]}}}}\n") +
          kSensors);
  const std::string data = (dir.path() / "data").string();
  RunAssembly writer_run = assembleRun(sim_config, {}, data, AssemblyScope::kSourceOnly);
  exportDataset(writer_run, data, {});
  for (const char* file : {"cam0.images.bin", "cam0_image_truth.csv", "cam0_faults.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(data) / file)) << file;
  }
  const std::string folder_config =
      dir.write("folder.yaml", "source: {plugin: folder, path: data}\n" + std::string(kSensors));
  RunAssembly replay = assembleRun(folder_config, {}, "", AssemblyScope::kSourceOnly);
  openSource(replay);
  size_t images = 0;
  Measurement m;
  conformance::StreamDigest replay_digest;
  while (replay.source->next(m)) {
    if (const auto* image = std::get_if<Image>(&m.data)) {
      EXPECT_EQ(image->width, 160);
      EXPECT_EQ(image->data.size(), 160u * 120u);
      ++images;
    }
    EXPECT_GE(stampOf(m.data), fromSeconds(1700000030.0));
    replay_digest.add(m);
  }
  for (const GroundTruthPose& pose : replay.source->groundTruth()) replay_digest.add(pose);
  EXPECT_EQ(images, 16u);  // 30.0 .. 31.5 s at 10 Hz

  RunAssembly live = assembleRun(sim_config, {}, "", AssemblyScope::kSourceOnly);
  openSource(live);
  const conformance::StreamDigest live_digest = digestOf(live);
  EXPECT_EQ(live_digest.count(), replay_digest.count());
  EXPECT_EQ(live_digest.value(), replay_digest.value());
  // A data set written from the folder source keeps the truth file (writeExtras copies it).
  const std::string copy = (dir.path() / "copy").string();
  replay.source->writeExtras(copy);
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(copy) / "cam0_image_truth.csv"));
}

// stamp_shift_s is applied by `vilog run` between the source and the plugins: `vilog sim` writes
// the data unshifted (the folder's data equal the live simulator's without any shift).
TEST(DatasetExport, StampShiftsAreNotWrittenIntoTheDataSet) {
  ScratchDir dir("export_shift");
  std::string shifted = simConfig();
  shifted.replace(shifted.find("cam0: {plugin: camera,"), 22,
                  "cam0: {plugin: camera, stamp_shift_s: -0.012,");
  shifted.replace(shifted.find("gnss0: {plugin: gnss}"), 21,
                  "gnss0: {plugin: gnss, stamp_shift_s: 0.3}");
  const std::string data = (dir.path() / "data").string();
  RunAssembly writer_run =
      assembleRun(dir.write("shifted.yaml", shifted), {}, data, AssemblyScope::kSourceOnly);
  ASSERT_TRUE(writer_run.sensors[3].node.stamp_shift_s.has_value());
  exportDataset(writer_run, data, {});

  RunAssembly live =
      assembleRun(dir.write("sim.yaml", simConfig()), {}, "", AssemblyScope::kSourceOnly);
  openSource(live);
  const std::string folder =
      dir.write("folder.yaml", "source: {plugin: folder, path: data}\n" + std::string(kSensors));
  RunAssembly replay = assembleRun(folder, {}, "", AssemblyScope::kSourceOnly);
  openSource(replay);
  EXPECT_EQ(digestOf(live).value(), digestOf(replay).value());
}

TEST(DatasetExport, SensorADataSetCannotHoldIsAConfigError) {
  ScratchDir dir("export_radar");
  const std::string config = dir.write(
      "sim.yaml", "source: {plugin: sim, duration_s: 3}\nsensors:\n  radar0: {plugin: radar}\n");
  RunAssembly run = assembleRun(config, {}, "", AssemblyScope::kSourceOnly);
  try {
    exportDataset(run, (dir.path() / "data").string(), {});
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.keyPath(), "sensors.radar0.plugin");
    EXPECT_NE(std::string(e.what()).find("sim.yaml:3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vilog::kernel
