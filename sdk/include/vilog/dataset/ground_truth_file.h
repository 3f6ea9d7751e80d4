#pragma once
#include <string>
#include <vector>

#include "vilog/export.h"
#include "vilog/measurements/ground_truth.h"

namespace vilog::dataset {

/// Reads a TUM trajectory file as written into a data set ("t x y z qx qy qz qw", '#' comments
/// and blank lines skipped; t parsed exactly to ns with parseSeconds). Throws InputError naming
/// the file and line for a malformed line, a non-finite value or a stamp before the previous one.
VILOG_API std::vector<GroundTruthPose> readGroundTruthFile(const std::string& path);

/// Writes poses as a TUM trajectory file (a '#' header line, then "t x y z qx qy qz qw" with t
/// from formatSeconds and the doubles in shortest round-trip form). Throws InputError for a
/// stamp before the previous one, a non-finite value, or a file that cannot be written.
VILOG_API void writeGroundTruthFile(const std::string& path,
                                    const std::vector<GroundTruthPose>& poses);

}  // namespace vilog::dataset
