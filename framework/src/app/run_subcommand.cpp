// `vilog run CONFIG [--out DIR] [--set KEY=VALUE ...]`: validates the whole configuration (every
// key, every plugin, every plugin's parameters) before anything else, then runs the estimator
// (pipeline/estimator_run.h) and writes the output folder.
#include <chrono>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "app/command.h"
#include "pipeline/estimator_run.h"
#include "pipeline/run_assembly.h"

namespace vilog::app {

Command registerRunCommand(CLI::App& root) {
  CLI::App* sub = root.add_subcommand("run", "run the estimator on the configured data");
  struct Options {
    std::string config;
    std::string out;
    std::vector<std::string> sets;
  };
  auto options = std::make_shared<Options>();
  sub->add_option("CONFIG", options->config, "run configuration (YAML)")->required();
  sub->add_option("--out", options->out, "output folder (overrides output.dir)");
  sub->add_option("--set", options->sets, "override a config key: KEY=VALUE (VALUE is YAML)")
      ->allow_extra_args(false);
  return {sub, [options]() -> int {
            kernel::EstimatorRunOptions run_options;
            run_options.started = std::chrono::steady_clock::now();
            kernel::RunAssembly run = kernel::assembleRun(options->config, options->sets,
                                                          options->out,
                                                          kernel::AssemblyScope::kEverything);
            spdlog::info("configuration {} is valid: source '{}', policy '{}', {} sensor(s)",
                         options->config, run.effective["source"]["plugin"].as<std::string>(),
                         run.effective["policy"]["plugin"].as<std::string>(), run.sensors.size());
            kernel::EstimatorTotals totals;
            {
              kernel::EstimatorRun estimator(run, run_options);
              totals = estimator.execute();
            }
            spdlog::info(
                "{} measurement(s), {} keyframe(s), {} window(s), {:.3f} s of data in {:.3f} s; "
                "last topology '{}'; outputs in {}",
                totals.measurements, totals.keyframes, totals.windows, totals.data_duration_s,
                totals.wall_s, totals.topology, run.output_dir);
            return kExitOk;
          }};
}

}  // namespace vilog::app
