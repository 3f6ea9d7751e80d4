#include "eval/eval_command.h"

#include <cmath>
#include <cstdio>
#include <ostream>
#include <stdexcept>
#include <utility>

#include "eval/ape.h"
#include "eval/association.h"
#include "vilog/errors.h"

namespace vilog::eval {
namespace {

template <typename Parse>
auto parseOption(Parse parse, const std::string& value, const char* key, const char* expected) {
  try {
    return parse(value);
  } catch (const std::invalid_argument&) {
    throw ConfigError(key, std::string(expected) + " (got '" + value + "')");
  }
}

std::string formatNumber(double value, const char* format = "%.17g") {
  char text[64];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

std::string alignmentTitle(Alignment alignment) {
  switch (alignment) {
    case Alignment::kNone: return "(not aligned)";
    case Alignment::kSe3: return "(with SE(3) Umeyama alignment)";
    case Alignment::kSim3: return "(with Sim(3) Umeyama alignment)";
  }
  return "";
}

std::string evoTitle(const EvalResult& r) {
  std::string title = std::string(r.rpe ? "RPE" : "APE") + " w.r.t. " +
                      poseRelationTitle(r.relation) + " (" + poseRelationUnit(r.relation) + ")\n";
  if (r.rpe) {
    title += "for delta = " + formatNumber(r.rpe_options.delta, "%g") + " (" +
             deltaUnitName(r.rpe_options.unit) + ") using " +
             (r.rpe_options.all_pairs ? "all pairs" : "consecutive pairs") + "\n";
  }
  return title + alignmentTitle(r.alignment);
}

std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char esc[8];
          std::snprintf(esc, sizeof(esc), "\\u%04x", c);
          out += esc;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string jsonNumber(double value) {
  return std::isfinite(value) ? formatNumber(value) : std::string("null");
}

}  // namespace

EvalResult evaluate(const EvalOptions& options) {
  EvalResult r;
  r.format = parseOption(parseTrajectoryFormat, options.format, "--format",
                         "one of tum, kitti, euroc");
  r.alignment = parseOption(parseAlignment, options.align, "--align", "one of se3, sim3, none");
  r.relation = parseOption(parsePoseRelation, options.relation, "--relation",
                           "one of trans, angle_deg, full");
  r.rpe = options.rpe;
  if (r.rpe && !options.series.empty()) {
    throw ConfigError("--series", "the per-pose errors of the APE: not with --rpe");
  }
  if (r.rpe) {
    r.rpe_options.relation = r.relation;
    r.rpe_options.unit =
        parseOption(parseDeltaUnit, options.unit, "--unit", "one of frames, m");
    r.rpe_options.delta = options.delta;
    r.rpe_options.all_pairs = options.all_pairs;
    if (!(options.delta > 0.0) || !std::isfinite(options.delta) ||
        (r.rpe_options.unit == DeltaUnit::kFrames && options.delta != std::floor(options.delta))) {
      throw ConfigError("--delta", r.rpe_options.unit == DeltaUnit::kFrames
                                       ? "a positive integer number of frames (got " +
                                             formatNumber(options.delta, "%g") + ")"
                                       : "a positive path length in metres (got " +
                                             formatNumber(options.delta, "%g") + ")");
    }
  }

  // Read: both KITTI, or a TUM estimate against a TUM / EuRoC ground truth. The metrics run on
  // evo's pose matrices: KITTI's as written, the others from their quaternions.
  PoseMatrices est;
  PoseMatrices ref;
  std::vector<Timestamp> stamps;  // the estimate's, of each matched pair
  if (r.format == TrajectoryFormat::kKitti) {
    const PoseMatrices estimate = readKittiPoseMatrices(options.estimate);
    const PoseMatrices groundtruth = readKittiPoseMatrices(options.groundtruth);
    r.estimate_poses = estimate.size();
    r.groundtruth_poses = groundtruth.size();
    const Association association = associateByIndex(estimate.size(), groundtruth.size());
    est = selectPoses(estimate, association.estimate_ids);
    ref = selectPoses(groundtruth, association.groundtruth_ids);
    r.matched_poses = association.size();
    for (std::size_t i = 0; i < association.size(); ++i) stamps.push_back(fromSeconds(i));
  } else {
    const Trajectory estimate = readTumTrajectory(options.estimate);
    const Trajectory groundtruth = readTrajectory(options.groundtruth, r.format);
    r.estimate_poses = estimate.size();
    r.groundtruth_poses = groundtruth.size();
    const Association association = associateByTime(estimate, groundtruth, kEvoMaxTimeDiff);
    const Trajectory matched = selectPoses(estimate, association.estimate_ids);
    for (const StampedPose& pose : matched) stamps.push_back(pose.t);
    est = toPoseMatrices(matched);
    ref = toPoseMatrices(selectPoses(groundtruth, association.groundtruth_ids));
    r.matched_poses = association.size();
  }

  r.alignment_transform = alignPoses(est, ref, r.alignment);
  if (r.alignment != Alignment::kNone) {
    r.alignment_axis_sigma_deg = alignmentAxisSigmaDeg(est, ref);
    r.alignment_rotation_weak = alignmentRotationIsWeak(
        r.alignment_axis_sigma_deg, computeStatistics(computeApe(est, ref, PoseRelation::kRotationAngleDeg)).rmse);
  }

  if (r.rpe) {
    RpeResult rpe = computeRpe(est, ref, r.rpe_options);
    r.rpe_pairs = std::move(rpe.pairs);
    r.errors = std::move(rpe.errors);
  } else {
    r.errors = computeApe(est, ref, r.relation);
  }
  if (!options.series.empty()) r.series = computeErrorSeries(est, ref, std::move(stamps));
  r.stats = computeStatistics(r.errors);
  r.title = evoTitle(r);
  return r;
}

void printEvalTable(const EvalOptions& options, const EvalResult& r, std::ostream& out) {
  const Sim3Transform& T = r.alignment_transform;
  out << r.title << "\n\n";
  out << "estimate        " << options.estimate << " (" << r.estimate_poses << " poses, "
      << (r.format == TrajectoryFormat::kKitti ? "kitti" : "tum") << ")\n";
  out << "ground truth    " << options.groundtruth << " (" << r.groundtruth_poses << " poses, "
      << formatName(r.format) << ")\n";
  out << "matched poses   " << r.matched_poses
      << (r.format == TrajectoryFormat::kKitti
              ? " (by index)"
              : " (nearest stamp within " + formatNumber(kEvoMaxTimeDiff, "%g") + " s)")
      << "\n";
  if (r.alignment == Alignment::kNone) {
    out << "alignment       none\n";
  } else {
    out << "alignment       " << (r.alignment == Alignment::kSim3 ? "Sim(3)" : "SE(3)")
        << " Umeyama, estimate onto ground truth, all matched poses\n";
    for (int row = 0; row < 3; ++row) {
      out << (row == 0 ? "  rotation      [" : "                [");
      for (int col = 0; col < 3; ++col) {
        out << formatNumber(T.R(row, col), "%12.9f") << (col < 2 ? " " : "]\n");
      }
    }
    out << "  translation   [" << formatNumber(T.t.x(), "%.6f") << " "
        << formatNumber(T.t.y(), "%.6f") << " " << formatNumber(T.t.z(), "%.6f") << "] m\n";
    out << "  scale         " << formatNumber(T.s, "%.9f") << "\n";
    if (r.alignment_rotation_weak) {
      out << "  warning       the positions lie close to one line: the alignment's rotation about it is known\n"
             "                to only ~"
          << formatNumber(r.alignment_axis_sigma_deg, "%.2g")
          << " deg, and rotation errors after alignment measure that, not the estimate\n"
             "                (--align none for an estimate in the ground truth's frame)\n";
    }
  }
  out << (r.rpe ? "pose pairs      " : "error values    ") << r.errors.size() << "\n\n";
  const std::pair<const char*, double> rows[] = {
      {"rmse", r.stats.rmse}, {"mean", r.stats.mean}, {"median", r.stats.median},
      {"std", r.stats.std},   {"min", r.stats.min},   {"max", r.stats.max},
      {"sse", r.stats.sse}};
  for (const auto& [name, value] : rows) {
    char line[96];
    std::snprintf(line, sizeof(line), "%10s\t%.6f\n", name, value);
    out << line;
  }
}

void printEvalJson(const EvalOptions& options, const EvalResult& r, std::ostream& out) {
  const Sim3Transform& T = r.alignment_transform;
  out << "{\n";
  out << "  \"metric\": " << jsonString(r.rpe ? "rpe" : "ape") << ",\n";
  out << "  \"title\": " << jsonString(r.title) << ",\n";
  out << "  \"estimate\": " << jsonString(options.estimate) << ",\n";
  out << "  \"groundtruth\": " << jsonString(options.groundtruth) << ",\n";
  out << "  \"format\": " << jsonString(formatName(r.format)) << ",\n";
  out << "  \"pose_relation\": " << jsonString(poseRelationTitle(r.relation)) << ",\n";
  out << "  \"unit\": " << jsonString(poseRelationUnit(r.relation)) << ",\n";
  out << "  \"estimate_poses\": " << r.estimate_poses << ",\n";
  out << "  \"groundtruth_poses\": " << r.groundtruth_poses << ",\n";
  out << "  \"matched_poses\": " << r.matched_poses << ",\n";
  out << "  \"association\": "
      << (r.format == TrajectoryFormat::kKitti
              ? std::string("{\"method\": \"index\"}")
              : "{\"method\": \"nearest_time\", \"max_diff_s\": " + jsonNumber(kEvoMaxTimeDiff) +
                    "}")
      << ",\n";
  out << "  \"alignment\": {\"method\": " << jsonString(alignmentName(r.alignment))
      << ", \"rotation\": [";
  for (int row = 0; row < 3; ++row) {
    out << (row ? ", [" : "[") << jsonNumber(T.R(row, 0)) << ", " << jsonNumber(T.R(row, 1))
        << ", " << jsonNumber(T.R(row, 2)) << "]";
  }
  out << "], \"translation\": [" << jsonNumber(T.t.x()) << ", " << jsonNumber(T.t.y()) << ", "
      << jsonNumber(T.t.z()) << "], \"scale\": " << jsonNumber(T.s) << "},\n";
  if (r.rpe) {
    out << "  \"delta\": " << jsonNumber(r.rpe_options.delta) << ",\n";
    out << "  \"delta_unit\": " << jsonString(deltaUnitName(r.rpe_options.unit)) << ",\n";
    out << "  \"all_pairs\": " << (r.rpe_options.all_pairs ? "true" : "false") << ",\n";
    out << "  \"rel_delta_tol\": " << jsonNumber(r.rpe_options.rel_delta_tol) << ",\n";
  }
  out << "  \"n_values\": " << r.errors.size() << ",\n";
  out << "  \"stats\": {\"rmse\": " << jsonNumber(r.stats.rmse)
      << ", \"mean\": " << jsonNumber(r.stats.mean)
      << ", \"median\": " << jsonNumber(r.stats.median)
      << ", \"std\": " << jsonNumber(r.stats.std) << ", \"min\": " << jsonNumber(r.stats.min)
      << ", \"max\": " << jsonNumber(r.stats.max) << ", \"sse\": " << jsonNumber(r.stats.sse)
      << "}\n";
  out << "}\n";
}

int runEval(const EvalOptions& options, std::ostream& out) {
  const EvalResult result = evaluate(options);
  if (!options.series.empty()) {
    writeErrorSeriesCsv(result.series, options.series, result.format == TrajectoryFormat::kKitti);
  }
  if (options.json) {
    printEvalJson(options, result, out);
  } else {
    printEvalTable(options, result, out);
  }
  return 0;
}

}  // namespace vilog::eval
