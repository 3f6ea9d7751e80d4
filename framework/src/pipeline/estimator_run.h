#pragma once
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "pipeline/run_assembly.h"

namespace vilog::kernel {

class GraphManager;
class ServiceRegistryImpl;
class StateRegistryImpl;

/// What a run did, for the program's last log line (summary.json has the rest).
///   measurements   handed to the sensors; windows solved; keyframes made.
///   data_duration_s  newest minus oldest measurement stamp; wall_s since `started`.
///   topology       the last window's topology.
struct EstimatorTotals {
  std::int64_t measurements = 0;
  std::int64_t windows = 0;
  std::int64_t keyframes = 0;
  double data_duration_s = 0.0;
  double wall_s = 0.0;
  std::string topology;
};

/// Options of a run loop.
///   progress         print a progress line on stderr about every `progress_period_s` of wall
///                    time (data time done / total, windows per second, current topology).
///   started          when the process started, for wall_s and the realtime factor.
struct EstimatorRunOptions {
  bool progress = true;
  double progress_period_s = 2.0;
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
};

/// The estimator's run loop (docs/estimator_protocol.md) over an assembled run: initialises
/// every sensor (SensorContext: the state registry, the graph manager, the services, its
/// logger), opens the source, hands each measurement to its sensor's consume() (by
/// Measurement.sensor) in stream order (a sensor's stamp_shift_s added to its stamps first, the
/// stream re-sorted: StampShifter), makes keyframes on schedule after each measurement,
/// solves a window whenever the graph manager is ready (and once more at the end of the data),
/// and writes everything through RunOutputs into the run's output folder. Ground truth goes to
/// RunOutputs::finish only: the estimator never sees it.
///
/// Errors: a sensor that throws while running is marked failed for the window and the run
/// goes on; a source error (ConfigError, InputError) and a failed initialize() propagate.
/// The sensors keep pointers into this object (their SensorContext): they must not use them
/// after execute() returns.
class EstimatorRun {
 public:
  explicit EstimatorRun(RunAssembly& run, EstimatorRunOptions options = {});
  ~EstimatorRun();
  EstimatorRun(const EstimatorRun&) = delete;
  EstimatorRun& operator=(const EstimatorRun&) = delete;

  /// Runs to the end of the data; writes the output folder; returns the totals.
  EstimatorTotals execute();

 private:
  RunAssembly& run_;
  EstimatorRunOptions options_;
  std::unique_ptr<StateRegistryImpl> states_;
  std::unique_ptr<ServiceRegistryImpl> services_;
  std::unique_ptr<GraphManager> graph_;
};

}  // namespace vilog::kernel
