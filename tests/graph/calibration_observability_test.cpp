// The local observability of the calibration states (eq. 18): rank and smallest eigenvalue of
// Λ_θ, the Schur complement of the window's information onto the `calib/...` blocks (no calibration
// prior here: σ₀ = 1, the eigenvalues are the information itself).
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "graph_test_util.h"

namespace vilog::kernel::test {
namespace {

TEST(CalibrationObservability, SchurComplementOntoCalibrationBlocks) {
  GraphOptions options;
  options.keyframe.max_interval = seconds(1.0);
  options.calibration_hold_below = 0.1;  // below the 0.8 this window gives: nothing held
  GraphFixture f(options);
  auto s = f.addSensor("cam0", 'V');
  const double zero = 0.0;
  f.states.create("calib/cam0/dt", ManifoldKind::kEuclidean, 1, &zero, "cam0");
  f.states.create("calib/cam0/unseen", ManifoldKind::kEuclidean, 1, &zero, "cam0");
  s->on_keyframe = [&](const KeyframeInfo& k) {
    f.states.create("test/" + std::to_string(k.id) + "/x", ManifoldKind::kEuclidean, 1, &zero,
                    "cam0", k.id);
  };
  s->on_emit = [&](WindowBatch& batch) {
    // x: information 1 (σ = 1); x − dt: information 4 (σ = 0.5).
    batch.add(std::make_shared<AbsoluteFactor>('V', 0, "test/0/x", Eigen::VectorXd::Constant(1, 1.0), 1.0));
    batch.add(std::make_shared<OffsetFactor>('V', 0, "test/0/x", "calib/cam0/dt",
                                             Eigen::VectorXd::Constant(1, 0.2), 0.5));
  };
  f.graph->scheduleKeyframe(0);
  const WindowRecord r = f.graph->solveWindow().record;
  // H = [[5, −4], [−4, 4]] over (x, dt): Λ_θ = 4 − 16/5 = 0.8. The unused block is not counted.
  EXPECT_EQ(r.calib_rank, 1);
  EXPECT_NEAR(r.calib_min_eigenvalue, 0.8, 1e-9);
  // Held constant: not estimated, no Λ_θ.
  f.states.setConstant("calib/cam0/dt", true);
  s->on_emit = nullptr;
  f.graph->scheduleKeyframe(seconds(0.0) + seconds(5.0));
  EXPECT_EQ(f.graph->solveWindow().record.calib_rank, -1);
}

TEST(CalibrationObservability, FeaturesEliminatedOneByOneGiveTheDenseResult) {
  // Two "features" f1, f2 each tied to x and to dt; x tied to dt; eliminating the features one
  // by one and then x must equal the dense Schur complement onto dt.
  GraphOptions options;
  options.keyframe.max_interval = seconds(1.0);
  options.calibration_hold_below = 0.1;
  GraphFixture f(options);
  auto s = f.addSensor("cam0", 'V');
  const double zero = 0.0;
  f.states.create("calib/cam0/dt", ManifoldKind::kEuclidean, 1, &zero, "cam0");
  s->on_keyframe = [&](const KeyframeInfo& k) {
    f.states.create("test/0/x", ManifoldKind::kEuclidean, 1, &zero, "cam0", k.id);
    f.states.create("feat/cam0/1", ManifoldKind::kEuclidean, 1, &zero, "cam0", k.id);
    f.states.create("feat/cam0/2", ManifoldKind::kEuclidean, 1, &zero, "cam0", k.id);
  };
  auto c = [](double v) { return Eigen::VectorXd::Constant(1, v); };
  s->on_emit = [&](WindowBatch& batch) {
    batch.add(std::make_shared<AbsoluteFactor>('V', 0, "test/0/x", c(1.0), 1.0));            // 1
    batch.add(std::make_shared<OffsetFactor>('V', 0, "test/0/x", "calib/cam0/dt", c(0.1), 0.5));  // 4
    batch.add(std::make_shared<OffsetFactor>('V', 0, "test/0/x", "feat/cam0/1", c(0.2), 1.0));  // 1
    batch.add(std::make_shared<OffsetFactor>('V', 0, "calib/cam0/dt", "feat/cam0/1", c(0.3), 1.0));
    batch.add(std::make_shared<OffsetFactor>('V', 0, "test/0/x", "feat/cam0/2", c(0.2), 0.5));  // 4
    batch.add(std::make_shared<OffsetFactor>('V', 0, "calib/cam0/dt", "feat/cam0/2", c(0.3), 1.0));
  };
  f.graph->scheduleKeyframe(0);
  const WindowRecord r = f.graph->solveWindow().record;
  // Dense, by hand, over (f1, f2, x, dt):
  Eigen::Matrix4d H;
  H << 2, 0, -1, -1,   //
      0, 5, -4, -1,    //
      -1, -4, 10, -4,  //
      -1, -1, -4, 6;
  const Eigen::Matrix3d A = H.topLeftCorner<3, 3>();
  const double lambda = H(3, 3) - (H.block<1, 3>(3, 0) * A.inverse() * H.block<3, 1>(0, 3))(0, 0);
  EXPECT_EQ(r.calib_rank, 1);
  EXPECT_NEAR(r.calib_min_eigenvalue, lambda, 1e-9);
  EXPECT_GT(lambda, 0.1);
}

}  // namespace
}  // namespace vilog::kernel::test
