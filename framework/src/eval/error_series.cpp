#include "eval/error_series.h"

#include <cstdio>
#include <fstream>
#include <utility>

#include "eval/ape.h"
#include "vilog/errors.h"

namespace vilog::eval {

ErrorSeries computeErrorSeries(const PoseMatrices& estimate, const PoseMatrices& groundtruth,
                               std::vector<Timestamp> stamps) {
  ErrorSeries series;
  series.translation_m = computeApe(estimate, groundtruth, PoseRelation::kTranslation);
  series.rotation_deg = computeApe(estimate, groundtruth, PoseRelation::kRotationAngleDeg);
  if (stamps.size() != estimate.size()) {
    throw InputError("an error series needs one stamp a pose (" + std::to_string(stamps.size()) +
                     " stamps, " + std::to_string(estimate.size()) + " poses)");
  }
  series.stamps = std::move(stamps);
  return series;
}

void writeErrorSeriesCsv(const ErrorSeries& series, const std::string& path, bool by_index) {
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot write the error series");
  out << (by_index ? "index" : "stamp_s") << ",translation_error_m,rotation_error_deg\n";
  for (std::size_t i = 0; i < series.stamps.size(); ++i) {
    char errors[64];
    std::snprintf(errors, sizeof(errors), ",%.9f,%.9f\n", series.translation_m[i],
                  series.rotation_deg[i]);
    out << (by_index ? std::to_string(i) : formatSeconds(series.stamps[i])) << errors;
  }
  if (!out) throw InputError(path + ": cannot write the error series");
}

}  // namespace vilog::eval
