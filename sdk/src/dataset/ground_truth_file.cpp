// Ground truth as TUM text: "t x y z qx qy qz qw", t with nine decimals (exact ns), the doubles
// in shortest round-trip form.
#include <cmath>
#include <stdexcept>

#include "buffered_file.h"
#include "number_text.h"
#include "stream_format.h"
#include "vilog/dataset/ground_truth_file.h"
#include "vilog/errors.h"

namespace vilog::dataset {

std::vector<GroundTruthPose> readGroundTruthFile(const std::string& path) {
  static const char* const kColumns[] = {"timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
  detail::InputFile file;
  file.open(path);
  std::vector<GroundTruthPose> poses;
  std::string line;
  std::vector<std::string_view> fields;
  std::uint64_t line_number = 0;
  while (file.readLine(line)) {
    ++line_number;
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string where = path + ":" + std::to_string(line_number);
    detail::splitFields(line, ' ', fields);
    if (fields.size() != 8) {
      throw InputError(where + ": " + std::to_string(fields.size()) +
                       " fields, expected 8 (t x y z qx qy qz qw): '" + line + "'");
    }
    GroundTruthPose pose;
    try {
      pose.stamp = parseSeconds(std::string(fields[0]));
    } catch (const std::invalid_argument&) {
      throw InputError(where + ": timestamp '" + std::string(fields[0]) +
                       "' is not a time in seconds");
    }
    const std::string at = where + " (stamp " + formatSeconds(pose.stamp) + " s)";
    double v[8];
    for (int i = 1; i < 8; ++i) {
      if (!detail::parseDouble(fields[i], v[i])) {
        throw InputError(at + ": " + kColumns[i] + " '" + std::string(fields[i]) +
                         "' is not a number");
      }
      if (!std::isfinite(v[i])) {
        throw InputError(at + ": " + kColumns[i] + " is " +
                         (std::isnan(v[i]) ? "NaN" : "infinite"));
      }
    }
    if (!poses.empty() && pose.stamp < poses.back().stamp) {
      throw InputError(at + ": stamp is before the previous one " +
                       formatSeconds(poses.back().stamp) + " s (stamps must not decrease)");
    }
    pose.T_w_b.p = Eigen::Vector3d(v[1], v[2], v[3]);
    pose.T_w_b.q = Eigen::Quaterniond(v[7], v[4], v[5], v[6]);  // w, x, y, z
    poses.push_back(pose);
  }
  return poses;
}

void writeGroundTruthFile(const std::string& path, const std::vector<GroundTruthPose>& poses) {
  // Check everything first, so a bad trajectory leaves no half-written file behind.
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const GroundTruthPose& pose = poses[i];
    if (!pose.T_w_b.p.allFinite() || !pose.T_w_b.q.coeffs().allFinite()) {
      throw InputError(path + ": ground-truth pose " + std::to_string(i) + " at " +
                       formatSeconds(pose.stamp) + " s has a non-finite value");
    }
    if (i > 0 && pose.stamp < poses[i - 1].stamp) {
      throw InputError(path + ": ground-truth pose " + std::to_string(i) + " at " +
                       formatSeconds(pose.stamp) + " s is before the previous one at " +
                       formatSeconds(poses[i - 1].stamp) + " s");
    }
  }
  detail::OutputFile file;
  file.open(path);
  file.write(std::string(detail::kTumHeader) + "\n");
  std::string line;
  for (const GroundTruthPose& pose : poses) {
    line = formatSeconds(pose.stamp);
    const Eigen::Quaterniond& q = pose.T_w_b.q;
    for (double v : {pose.T_w_b.p.x(), pose.T_w_b.p.y(), pose.T_w_b.p.z(), q.x(), q.y(), q.z(),
                     q.w()}) {
      line += ' ';
      detail::appendDouble(line, v);
    }
    line += '\n';
    file.write(line);
  }
  file.close();
}

}  // namespace vilog::dataset
