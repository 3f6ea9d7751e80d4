#pragma once
#include <vector>

namespace vilog::eval {

/// The statistics evo reports for an error array (evo.core.metrics.PE.get_all_statistics):
/// rmse = sqrt(mean(e²)), mean, median (mean of the two middle values for an even count),
/// std = population standard deviation (numpy's default ddof = 0), min, max, sse = Σ e².
struct ErrorStatistics {
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;
  double min = 0.0;
  double max = 0.0;
  double sse = 0.0;
};

/// Throws std::invalid_argument for an empty array (evo cannot compute them either).
ErrorStatistics computeStatistics(const std::vector<double>& errors);

}  // namespace vilog::eval
