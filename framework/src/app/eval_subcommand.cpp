// `vilog eval ESTIMATE GROUNDTRUTH ...`: APE / RPE of an estimate against ground truth, equal to
// what `evo_ape` / `evo_rpe` print for the same settings (evo takes the reference first; we take
// the estimate first). The work is in framework/src/eval/.
#include <iostream>
#include <memory>

#include "app/command.h"
#include "eval/eval_command.h"

namespace vilog::app {

Command registerEvalCommand(CLI::App& root) {
  auto options = std::make_shared<eval::EvalOptions>();
  CLI::App* app = root.add_subcommand(
      "eval", "Align an estimate onto ground truth and print APE (or RPE) as evo_ape/evo_rpe do");
  // The estimated trajectory: TUM (t x y z qx qy qz qw), or KITTI with --format kitti.
  app->add_option("ESTIMATE", options->estimate, "estimated trajectory (TUM, or KITTI)")
      ->required();
  // The reference trajectory, in the format --format names.
  app->add_option("GROUNDTRUTH", options->groundtruth,
                  "ground truth (TUM, KITTI, or EuRoC state_groundtruth CSV)")
      ->required();
  // File format: tum (both TUM), kitti (both KITTI, matched by index), euroc (GT EuRoC CSV,
  // estimate TUM).
  app->add_option("--format", options->format,
                  "tum | kitti (matched by index) | euroc (ground truth CSV, estimate TUM)")
      ->check(CLI::IsMember({"tum", "kitti", "euroc"}))
      ->capture_default_str();
  // Umeyama alignment of the estimate onto the ground truth before the errors are computed.
  app->add_option("--align", options->align,
                  "se3 (evo -a) | sim3 (evo -as, with scale) | none")
      ->check(CLI::IsMember({"se3", "sim3", "none"}))
      ->capture_default_str();
  // Which part of the error pose is measured: translation (m), rotation angle (deg), full.
  app->add_option("--relation", options->relation,
                  "trans (m) | angle_deg (deg) | full (unit-less |E - I|)")
      ->check(CLI::IsMember({"trans", "angle_deg", "full"}))
      ->capture_default_str();
  // Relative pose error (evo_rpe) instead of absolute pose error (evo_ape).
  CLI::Option* rpe = app->add_flag("--rpe", options->rpe, "relative pose error instead of APE");
  // RPE step between the two poses of a pair, in --unit.
  app->add_option("--delta", options->delta, "RPE step, in --unit")
      ->check(CLI::PositiveNumber)
      ->needs(rpe)
      ->capture_default_str();
  // Unit of the RPE step: poses, or metres of travelled path (10 % tolerance with --all-pairs).
  app->add_option("--unit", options->unit, "RPE step unit: frames | m (path length)")
      ->check(CLI::IsMember({"frames", "m"}))
      ->needs(rpe)
      ->capture_default_str();
  // RPE over every start pose rather than back-to-back pairs (evo --all_pairs).
  app->add_flag("--all-pairs,--all_pairs", options->all_pairs,
                "RPE: use all pairs, not only consecutive ones")
      ->needs(rpe);
  // Machine-readable output: one JSON object with the settings, alignment and statistics.
  app->add_flag("--json", options->json, "print JSON instead of the table");
  // Per matched pose, after the same alignment: the series behind the ATE and the ARE.
  app->add_option("--series", options->series,
                  "APE: write stamp_s,translation_error_m,rotation_error_deg per matched pose "
                  "(after the alignment) to this CSV file")
      ->excludes(rpe);

  Command command;
  command.app = app;
  command.run = [options]() { return eval::runEval(*options, std::cout); };
  return command;
}

}  // namespace vilog::app
