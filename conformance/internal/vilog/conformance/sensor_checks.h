#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "vilog/conformance/report.h"

namespace vilog::conformance {

/// What the sensor checks run.
///   fixture_file  a run config (DESIGN.md, "Config"): a short, noise-free simulated stream
///                 (`source.noise: false`, the true time offsets 0), `sensors:` with the
///                 in-tree IMU and the plugin under test, each told the true calibration.
///   overrides     `--set KEY=VALUE` texts applied to the fixture, as `vilog run` applies them.
///   plugin_name   the plugin under test: every sensor of the fixture whose `plugin` is this
///                 name is under test (at least one must be).
///   library_file  its library: the fixture's `plugin: NAME` must resolve to this very file.
///   first_dirs    folders searched for plugins before the fixture's own `plugin_paths` (the
///                 library's folder, so that it wins over an installed plugin of its name);
///   last_dirs     after them (the install's plugin folder beside the kit's shared library).
///   jacobian_relative_precision, relative_step_size   as FactorCheckOptions.
struct SensorCheckOptions {
  std::filesystem::path fixture_file;
  std::vector<std::string> overrides;
  std::string plugin_name;
  std::filesystem::path library_file;
  std::vector<std::filesystem::path> first_dirs;
  std::vector<std::filesystem::path> last_dirs;
  double jacobian_relative_precision = 1e-5;
  double relative_step_size = 1e-6;
};

/// The checks of a sensor plugin on its fixture (DESIGN.md, "Conformance kit"). The fixture runs
/// twice through the production estimator (the run assembly, the estimator's run loop, the graph
/// manager: EstimatorRun), every sensor behind a recording proxy that forwards each call and
/// sees what crosses the SDK. Every factor a sensor under test emits (in emit() and through
/// MarginalizationBatch::changes()) is checked when it is handed over, while its blocks are in
/// the window:
///   sensor.fixture            the fixture assembles and runs to its end; the plugin under test
///                             is the library's; its sensors emitted at least one factor;
///   sensor.runs_clean         no call of any sensor threw (a clean fixture is no reason to);
///   sensor.factors.blocks, .residual_dim, .outputs_written, .finite, .same_residual,
///   .jacobians                checkFactor() on every emitted factor at the truth (at the
///                             current estimate where there is no truth): the blocks exist and
///                             are not marginalised, the declared dimension and nothing written
///                             beyond it, every output written, finite, the same residual with
///                             and without Jacobians, the Jacobians against central differences
///                             on each block's manifold, scaled per residual row;
///   sensor.factors.zero_residual  max |e_i| <= the plugin's truthResidualTolerance() at the
///                             simulator's truth: every block the factor names set to the truth
///                             (nav/<kf>/pose and speed_bias: the ground truth at the keyframe's
///                             time in the estimator's world frame, the biases 0; calib/<s>/...:
///                             the source's truth.yaml), evaluated, restored bit for bit. SKIP,
///                             saying why, when the data is not noise-free, a true time offset
///                             is not 0 (first-order models such as eq. 8 and 13 are exact only
///                             at dt = 0: the other checks still run), the source has no ground
///                             truth or truth.yaml, or a block has no truth (a feature's depth);
///   sensor.ready_until        min(readyUntil(), stream time) never decreases (kTimestampMax,
///                             "nothing pending", reads as the stream time);
///   sensor.marginalised_blocks  no factor is handed over on a block after it left the window,
///                             and after each window no active factor of the sensor is on one;
///   sensor.deterministic      the second run is bit-identical to the first: every factor
///                             (keyframe, blocks, residual and Jacobians at the estimate and at
///                             the truth), every readyUntil() and report() value.
///   sensor.bad_input.nan, .inf, .empty, .out_of_order   one more run each, in which the sensors
///                             under test are handed bad copies of their measurements now and
///                             then (a NaN or an Inf value, nothing in it, the previous
///                             measurement again after the current one: see input_faults.h),
///                             besides the good ones: each must be dropped (or kept harmlessly)
///                             or refused with an InputError, never throw anything else; the run
///                             reaches its end, every factor the sensor hands over stays finite
///                             with every output written, and every state stays finite. SKIP
///                             when the kind means nothing for the sensor's measurements (an
///                             empty IMU sample or GNSS fix).
/// A fixture the kernel refuses (a ConfigError: unknown key, bad value) throws that ConfigError.
void checkSensor(const SensorCheckOptions& options, Report& report);

}  // namespace vilog::conformance
