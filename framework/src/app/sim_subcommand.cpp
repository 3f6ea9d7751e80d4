// `vilog sim CONFIG --out DIR [--set KEY=VALUE ...] [--bag FILE]`: writes the data set a source
// yields (normally the simulator) into a folder that the `folder` source reads back: every
// stream of the sensors the config names, the ground truth, the source's extras (the simulator's
// truth and outlier list) and the effective config.
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "app/command.h"
#include "pipeline/dataset_export.h"
#include "pipeline/run_assembly.h"

namespace vilog::app {
namespace {

int runSim(const std::string& config, const std::string& out,
           const std::vector<std::string>& sets, const std::string& bag) {
  kernel::RunAssembly run =
      kernel::assembleRun(config, sets, out, kernel::AssemblyScope::kSourceOnly);
  for (const kernel::SensorInstance& sensor : run.sensors) {
    if (sensor.node.stamp_shift_s) {
      spdlog::info("sim: {}.stamp_shift_s is applied by `vilog run` between the source and the "
                   "plugins; the data set is written unshifted",
                   sensor.node.path);
    }
  }
  if (!bag.empty()) {
    throw NotBuiltError("writing a ROS bag (--bag) is not built yet; write a folder with --out");
  }
  const kernel::ExportProgress done =
      kernel::exportDataset(run, run.output_dir, [](const kernel::ExportProgress& p) {
        spdlog::info("sim: {:.1f} / {:.1f} s of data ({:.0f} %), {:.1f}x real time", p.data_s,
                     p.total_s, p.total_s > 0 ? 100.0 * p.data_s / p.total_s : 100.0,
                     p.wall_s > 0 ? p.data_s / p.wall_s : 0.0);
      });
  spdlog::info("sim: wrote {} measurements of {} sensor(s) to {} in {:.1f} s", done.measurements,
               run.source_context.sensors.size(), run.output_dir, done.wall_s);
  return kExitOk;
}

}  // namespace

Command registerSimCommand(CLI::App& root) {
  CLI::App* sub = root.add_subcommand("sim", "write the simulated data set and its truth");
  struct Options {
    std::string config;
    std::string out;
    std::vector<std::string> sets;
    std::string bag;
  };
  auto options = std::make_shared<Options>();
  sub->add_option("CONFIG", options->config, "scenario configuration (YAML)")->required();
  sub->add_option("--out", options->out, "output folder for the data set")->required();
  sub->add_option("--set", options->sets, "override a config key: KEY=VALUE (VALUE is YAML)")
      ->allow_extra_args(false);
  sub->add_option("--bag", options->bag, "also write a ROS1 bag (not built yet)");
  return {sub, [options]() {
            return runSim(options->config, options->out, options->sets, options->bag);
          }};
}

}  // namespace vilog::app
