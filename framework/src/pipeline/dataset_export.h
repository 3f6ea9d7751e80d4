#pragma once
#include <cstddef>
#include <functional>
#include <string>

#include "pipeline/run_assembly.h"

namespace vilog::kernel {

/// How far an export got: measurements written, data seconds covered, wall seconds spent.
struct ExportProgress {
  std::size_t measurements = 0;
  double data_s = 0.0;
  double total_s = 0.0;
  double wall_s = 0.0;
};

/// Writes what the assembled run's source yields into the data-set folder `dir`
/// (docs/dataset_format.md): every stream of the sensors the config names, in the source's
/// order, its ground truth, its extras (the simulator's truth and outlier list) and the
/// effective config as `config.yaml`. Opens the source. `progress` (may be empty) is called
/// about every 2 s of wall time. Throws ConfigError for a sensor a data set cannot hold,
/// InputError for an unwritable folder or a bad measurement.
ExportProgress exportDataset(RunAssembly& run, const std::string& dir,
                             const std::function<void(const ExportProgress&)>& progress);

}  // namespace vilog::kernel
