#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gnss_generator.h"
#include "landmark_patches.h"
#include "ray_caster.h"
#include "scenario.h"
#include "sensor_setup.h"
#include "stream_generator.h"
#include "vilog/source_plugin.h"

namespace vilog::sim {

/// The `sim` source: generates the scenario (`urban`, `mav` or `file`) and the streams of the
/// sensors the config names — plugin "imu", "camera" (feature frames), "lidar" or "gnss" — on
/// demand, merged in non-decreasing stamp order, ties broken by the order of context.sensors.
/// Every stream draws from its own random stream (seed, sensor name); the trajectory and the
/// world from their own ("trajectory", "world"), so adding or removing a sensor changes no other
/// data. Stamps are on each sensor's clock: t_stamp = t_true − dt. What a sensor is (its rate,
/// a camera's intrinsics, extrinsics, time offset, lever arm) comes from source.truth.<name>
/// and the kind's model (source.imu, camera, lidar, gnss), never from the sensor's own node in
/// `sensors:`: that is the estimator's guess. Ground truth: the IMU pose T_w_b in the ENU frame
/// of source.origin at 100 Hz on the IMU clock. Beside the data, writeExtras() lists every
/// stream's faults (`<sensor>_faults.csv`, a camera's `<sensor>_tracks.csv`:
/// docs/dataset_format.md), which the estimator never reads.
///
/// A camera emits feature frames or, with `source.camera.output: images` (or its own
/// `source.truth.<name>.output`), rendered images (image_generator.h; their per-frame truth in
/// `<camera>_image_truth.csv`). `source.start_s`
/// skips the scenario's first seconds: no measurement of any stream and no ground-truth pose is
/// stamped before start_time_s + start_s (what remains is the same data as without it: the
/// streams are generated from the scenario start and cut; rendered frames before it are not
/// rendered at all). duration_s stays the scenario's length, so the data covers
/// [start_s, duration_s].
class SimSource : public SourcePlugin {
 public:
  SimSource();
  ~SimSource() override;

  ParamSchema parameters() const override;
  std::string exampleParameters() const override;
  void configure(const YAML::Node& params, const PluginContext& context) override;
  void open(const SourceContext& context) override;
  bool next(Measurement& out) override;
  std::optional<std::pair<Timestamp, Timestamp>> timeSpan() const override;
  bool hasGroundTruth() const override { return true; }
  std::vector<GroundTruthPose> groundTruth() const override;
  void writeExtras(const std::string& directory) const override;

  /// The generated scenario (valid after open()); for tests and tools.
  const Scenario& scenario() const { return *scenario_; }
  const RayCaster& caster() const { return *caster_; }
  /// The generator of the i-th requested sensor (in context.sensors order), for tests.
  StreamGenerator* generator(size_t i) const { return streams_[i].generator.get(); }

 private:
  struct Stream {
    std::string sensor;
    std::function<std::unique_ptr<StreamGenerator>()> make;  // a fresh generator of this stream
    // A fresh generator of the same schedule and fault list without the costly payload (an
    // image camera's: no rendering), for writeExtras; `make` when not set.
    std::function<std::unique_ptr<StreamGenerator>()> make_schedule;
    bool images = false;  // a camera in the image mode (its truth file is written beside the data)
    std::unique_ptr<StreamGenerator> generator;
    bool finished = false;
    FaultLog faults;  // the finished generator's list
    bool has_pending = false;
    MeasurementData pending;
  };

  void buildScenario(const std::string& config_dir);

  YAML::Node params_;
  std::string scenario_name_ = "urban";
  std::string config_dir_;
  std::uint64_t seed_ = 1;
  double duration_s_ = 0.0;
  Timestamp start_ns_ = 0;
  double skip_s_ = 0.0;    // source.start_s
  Timestamp begin_ns_ = 0; // start_ns_ + skip_s_: no measurement and no ground truth before it
  bool noise_ = true;
  GeodeticOrigin origin_;
  std::unique_ptr<Scenario> scenario_;
  std::unique_ptr<RayCaster> caster_;
  std::shared_ptr<const LandmarkPatches> patches_;  // built when a camera renders images
  std::vector<Stream> streams_;
  std::vector<ImuSetup> imus_;
  std::vector<CameraSetup> cameras_;
  std::vector<LidarSetup> lidars_;
  std::vector<GnssSetup> gnss_;
};

}  // namespace vilog::sim
