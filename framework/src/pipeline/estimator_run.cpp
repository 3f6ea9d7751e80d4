#include "pipeline/estimator_run.h"

#include <cstdio>
#include <map>
#include <set>

#include <spdlog/spdlog.h>

#include "graph/graph_manager.h"
#include "graph/graph_options.h"
#include "graph/service_registry.h"
#include "eval/umeyama.h"
#include "output/run_outputs.h"
#include "pipeline/stamp_shift.h"
#include "plugin_host/plugin_call.h"
#include "state/state_registry.h"

namespace vilog::kernel {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

EstimatorRun::EstimatorRun(RunAssembly& run, EstimatorRunOptions options)
    : run_(run),
      options_(options),
      states_(std::make_unique<StateRegistryImpl>()),
      services_(std::make_unique<ServiceRegistryImpl>()) {
  const YAML::Node estimator = run_.effective["estimator"];
  graph_ = std::make_unique<GraphManager>(*states_, *services_, graphOptionsFromConfig(estimator),
                                          run_.policy);
}

EstimatorRun::~EstimatorRun() {
  // The graph (whose Problem holds the plugins' factors) before the services and the registry.
  graph_.reset();
  if (services_) services_->clear();
}

EstimatorTotals EstimatorRun::execute() {
  // Every sensor is initialised before any data: its calibration blocks, its services.
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < run_.sensors.size(); ++i) {
    SensorInstance& sensor = run_.sensors[i];
    run_.loggers.push_back(std::make_unique<PluginLogger>(sensor.node.instance));
    const SensorContext context{sensor.node.instance, states_.get(), graph_.get(),
                                services_.get(), run_.loggers.back().get()};
    const std::shared_ptr<SensorPlugin> plugin = sensor.plugin;
    callPlugin(sensor.node.path, "initialize()", [&] { plugin->initialize(context); });
    index[sensor.node.instance] = i;
  }
  for (SensorInstance& sensor : run_.sensors) graph_->addSensor(sensor.node.instance, sensor.plugin);

  RunOutputs outputs(run_.output_dir, run_.effective);
  openSource(run_);
  const std::shared_ptr<SourcePlugin> source = run_.source;
  const auto span = callPlugin("source", "timeSpan()", [&] { return source->timeSpan(); });

  EstimatorTotals totals;
  const auto loop_start = std::chrono::steady_clock::now();
  auto last_progress = loop_start;
  Timestamp first_stamp = 0;
  Timestamp stream_time = 0;
  bool any = false;
  std::set<std::string> unknown_sensors;

  auto solve = [&]() {
    WindowResult result = graph_->solveWindow();
    // A world-frame change (the GNSS heading alignment) happens before this window's solve:
    // it applies to what left the window earlier, not to what leaves now.
    for (const Pose& T_new_old : graph_->takeWorldTransforms()) outputs.transformWorld(T_new_old);
    for (const KeyframeEstimate& k : result.marginalized) outputs.addMarginalized(k);
    outputs.addWindow(result.record);
    totals.topology = result.record.topology;
    ++totals.windows;
  };
  auto progress = [&](bool force) {
    if (!options_.progress) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && std::chrono::duration<double>(now - last_progress).count() <
                      options_.progress_period_s) {
      return;
    }
    last_progress = now;
    const double done = any ? toSeconds(stream_time - first_stamp) : 0.0;
    const double elapsed = std::max(1e-9, secondsSince(loop_start));
    char total[32] = "?";
    if (span) std::snprintf(total, sizeof(total), "%.1f", toSeconds(span->second - span->first));
    std::fprintf(stderr, "vilog run: %.1f / %s s of data, %.1f windows/s, topology %s\n", done,
                 total, static_cast<double>(totals.windows) / elapsed,
                 totals.topology.empty() ? "-" : totals.topology.c_str());
  };

  // sensors.<name>.stamp_shift_s: applied here, between the source and the plugins (the source
  // never sees it), the stream kept in stamp order.
  std::map<std::string, Timestamp> shifts;
  for (const SensorInstance& sensor : run_.sensors) {
    if (sensor.node.stamp_shift_s) {
      shifts[sensor.node.instance] = fromSeconds(*sensor.node.stamp_shift_s);
    }
  }
  StampShifter shifter(shifts);
  bool source_done = false;
  auto next = [&](Measurement& out) {
    if (!shifter.active()) return callPlugin("source", "next()", [&] { return source->next(out); });
    while (!shifter.pop(out)) {
      if (source_done) return false;
      Measurement raw;
      if (callPlugin("source", "next()", [&] { return source->next(raw); })) {
        shifter.push(std::move(raw));
      } else {
        source_done = true;
        shifter.finish();
      }
    }
    return true;
  };

  Measurement measurement;
  while (next(measurement)) {
    const Timestamp stamp = stampOf(measurement.data);
    if (!any) {
      first_stamp = stamp;
      stream_time = stamp;
      any = true;
    }
    // Before this measurement: a window waits until the stream moves past its newest keyframe.
    if (graph_->readyToSolveBefore(stamp, stream_time)) solve();
    stream_time = std::max(stream_time, stamp);
    const auto it = index.find(measurement.sensor);
    if (it == index.end()) {
      if (unknown_sensors.insert(measurement.sensor).second) {
        spdlog::warn("the source yields data of sensor '{}', which the config does not name: "
                     "ignored",
                     measurement.sensor);
      }
      continue;
    }
    SensorInstance& sensor = run_.sensors[it->second];
    const std::shared_ptr<SensorPlugin> plugin = sensor.plugin;
    graph_->noteMeasurement(sensor.node.instance, stamp);
    try {
      callPlugin(sensor.node.path, "consume()", [&] { plugin->consume(measurement.data); });
    } catch (const std::exception& e) {
      graph_->markFailed(sensor.node.instance, e.what());
    }
    ++totals.measurements;
    graph_->scheduleKeyframe(stream_time);
    progress(false);
  }
  // The end of the data: everything delivered is in; solve what is pending.
  if (graph_->hasPendingKeyframes()) solve();
  progress(true);

  totals.keyframes = graph_->keyframesCreated();
  totals.data_duration_s = any ? toSeconds(stream_time - first_stamp) : 0.0;
  totals.wall_s = secondsSince(options_.started);
  std::optional<std::vector<GroundTruthPose>> truth;
  if (callPlugin("source", "hasGroundTruth()", [&] { return source->hasGroundTruth(); })) {
    truth = callPlugin("source", "groundTruth()", [&] { return source->groundTruth(); });
  }
  const std::optional<eval::AccuracyMetrics> accuracy =
      outputs.finish(graph_->windowEstimates(), RunTotals{totals.data_duration_s, totals.wall_s}, truth);
  if (accuracy && eval::alignmentRotationIsWeak(accuracy->alignment_axis_sigma_deg, accuracy->are_deg)) {
    spdlog::warn(
        "summary.json's are_deg measures the alignment, not the estimate: the trajectory stays close to one "
        "line, so the SE(3) alignment's rotation about it is known to ~{:.2g} deg only (ate_m_noalign, or "
        "`vilog eval --align none`, compares without it)",
        accuracy->alignment_axis_sigma_deg);
  }
  return totals;
}

}  // namespace vilog::kernel
