// Marginalisation through the production GraphManager: on a linear-Gaussian chain of Euclidean
// states (relative-offset and absolute-position factors) solved with a small sliding window,
// the final window's estimate equals the full-batch solution of the same factors to 1e-9.
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <ceres/problem.h>
#include <ceres/solver.h>
#include <gtest/gtest.h>

#include "graph/factor_cost_function.h"
#include "graph/linear_system.h"
#include "graph_test_util.h"
#include "state/problem_options.h"

namespace vilog::kernel::test {
namespace {

std::string chainBlock(KeyframeId kf) { return "test/" + std::to_string(kf) + "/x"; }

Eigen::Vector3d truthAt(int k) { return Eigen::Vector3d(0.7 * k, std::sin(0.3 * k), 0.05 * k * k); }

// Deterministic pseudo-noise, different for each (k, channel).
Eigen::Vector3d noise(int k, int channel) {
  return 0.05 * Eigen::Vector3d(std::sin(1.3 * k + channel), std::cos(2.1 * k + 0.5 * channel),
                                std::sin(0.7 * k * k + channel));
}

GraphOptions tightOptions(int window) {
  GraphOptions options;
  options.window = window;
  options.lm_iterations_first = 20;
  options.lm_iterations_second = 30;
  options.function_tolerance = 0.0;
  options.gradient_tolerance = 0.0;
  options.parameter_tolerance = 0.0;
  options.keyframe.min_interval = 0;
  options.keyframe.max_interval = seconds(1.0);
  return options;
}

// The chain sensor: one R^3 block per keyframe, an offset factor to the previous keyframe, an
// absolute factor every third keyframe; it names its block for marginalisation with its keyframe.
struct ChainSetup {
  explicit ChainSetup(GraphOptions options) : fixture(std::move(options)) {
    sensor = fixture.addSensor("chain", 'X');
    sensor->on_keyframe = [this](const KeyframeInfo& k) {
      const Eigen::Vector3d initial = truthAt(static_cast<int>(k.id)) +
                                      Eigen::Vector3d(0.3, -0.2, 0.1) * std::sin(k.id + 1.0);
      fixture.states.create(chainBlock(k.id), ManifoldKind::kEuclidean, 3, initial.data(), "chain",
                            k.id);
      initial_values[chainBlock(k.id)] = initial;
    };
    sensor->on_emit = [this](WindowBatch& batch) {
      for (const KeyframeInfo& k : fixture.graph->keyframes()) {
        if (k.id <= last_emitted) continue;
        const int i = static_cast<int>(k.id);
        if (k.id > 0) {
          const Eigen::Vector3d z = truthAt(i) - truthAt(i - 1) + noise(i, 0);
          all.push_back(std::make_shared<OffsetFactor>('X', k.id, chainBlock(k.id - 1),
                                                       chainBlock(k.id), z, 0.1));
          batch.add(all.back());
        }
        if (i % 3 == 0) {
          all.push_back(std::make_shared<AbsoluteFactor>('G', k.id, chainBlock(k.id),
                                                         truthAt(i) + noise(i, 1), 0.5));
          batch.add(all.back());
        }
        last_emitted = k.id;
      }
    };
    sensor->on_marginalize = [](MarginalizationBatch& batch) {
      batch.marginalize(chainBlock(batch.leaving()));
    };
  }
  GraphFixture fixture;
  std::shared_ptr<HookSensor> sensor;
  std::vector<std::shared_ptr<const Factor>> all;
  std::map<std::string, Eigen::Vector3d> initial_values;
  KeyframeId last_emitted = kNoKeyframe;
};

// Solves every factor the chain ever made in one problem, from the same initial values.
std::map<std::string, Eigen::Vector3d> batchSolution(const ChainSetup& chain) {
  StateRegistryImpl states;
  for (const auto& [name, value] : chain.initial_values) {
    states.create(name, ManifoldKind::kEuclidean, 3, value.data(), "chain");
  }
  ceres::Problem problem(windowProblemOptions());
  for (const auto& factor : chain.all) {
    problem.AddResidualBlock(new FactorCostFunction(factor, states), nullptr,
                             gatherParameterBlocks(*factor, states));
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 100;
  options.function_tolerance = 0.0;
  options.gradient_tolerance = 0.0;
  options.parameter_tolerance = 0.0;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  std::map<std::string, Eigen::Vector3d> out;
  for (const auto& [name, value] : chain.initial_values) {
    out[name] = Eigen::Map<const Eigen::Vector3d>(states.find(name));
  }
  return out;
}

TEST(Marginalization, LinearChainFinalWindowEqualsFullBatch) {
  constexpr int kKeyframes = 14;
  constexpr int kWindow = 4;
  ChainSetup chain(tightOptions(kWindow));
  GraphManager& graph = *chain.fixture.graph;
  std::vector<KeyframeEstimate> left;
  for (int k = 0; k < kKeyframes; ++k) {
    const Timestamp t = seconds(k);
    ASSERT_EQ(graph.scheduleKeyframe(t), k);
    ASSERT_TRUE(graph.readyToSolve(t));
    const WindowResult result = graph.solveWindow();
    for (const auto& m : result.marginalized) left.push_back(m);
    EXPECT_LE(static_cast<int>(graph.keyframes().size()), kWindow);
  }
  ASSERT_EQ(static_cast<int>(left.size()), kKeyframes - kWindow);
  EXPECT_EQ(left.front().id, 0);
  // One prior, on the window's blocks only; the leaving blocks are gone from the registry.
  ASSERT_EQ(graph.priorIds().size(), 1u);
  for (const auto& block : graph.prior()->priorBlocks()) {
    EXPECT_NE(chain.fixture.states.find(block.name), nullptr) << block.name;
  }
  for (int k = 0; k < kKeyframes - kWindow; ++k) {
    EXPECT_EQ(chain.fixture.states.find(chainBlock(k)), nullptr);
    EXPECT_EQ(chain.fixture.states.find(state_names::navPose(k)), nullptr);
  }
  EXPECT_EQ(chain.sensor->marginalized.size(), left.size());

  const auto batch = batchSolution(chain);
  for (const KeyframeInfo& k : graph.keyframes()) {
    const Eigen::Vector3d window_estimate =
        Eigen::Map<const Eigen::Vector3d>(chain.fixture.states.find(chainBlock(k.id)));
    const Eigen::Vector3d batch_estimate = batch.at(chainBlock(k.id));
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(window_estimate[i], batch_estimate[i], 1e-9) << "keyframe " << k.id << " [" << i
                                                               << "]";
    }
  }
  // Not trivially equal to the initial values.
  EXPECT_GT((batch.at(chainBlock(kKeyframes - 1)) - chain.initial_values.at(chainBlock(kKeyframes - 1)))
                .norm(),
            1e-3);
}

TEST(Marginalization, DroppingInsteadOfMarginalizingDiffersFromBatch) {
  // With marginalize: false the leaving keyframe's information is lost: the estimate moves away
  // from the batch solution (shows the first test can fail).
  GraphOptions options = tightOptions(4);
  options.marginalize = false;
  ChainSetup chain(options);
  GraphManager& graph = *chain.fixture.graph;
  for (int k = 0; k < 14; ++k) {
    graph.scheduleKeyframe(seconds(k));
    graph.solveWindow();
  }
  EXPECT_TRUE(graph.priorIds().empty());
  const auto batch = batchSolution(chain);
  double worst = 0.0;
  for (const KeyframeInfo& k : graph.keyframes()) {
    const Eigen::Vector3d est =
        Eigen::Map<const Eigen::Vector3d>(chain.fixture.states.find(chainBlock(k.id)));
    worst = std::max(worst, (est - batch.at(chainBlock(k.id))).norm());
  }
  EXPECT_GT(worst, 1e-4);
}

TEST(Marginalization, SchurComplementOfAKnownSystem) {
  // H = [[4, 2], [2, 3]], g = [1, 2]: eliminating the first gives H* = 3 − 4/4 = 2 and
  // g* = 2 − 2·1/4 = 1.5; the square-root form reproduces them.
  Eigen::MatrixXd H(2, 2);
  H << 4, 2, 2, 3;
  Eigen::VectorXd g(2);
  g << 1, 2;
  Eigen::MatrixXd Hr;
  Eigen::VectorXd gr;
  schurComplement(H, g, 1, 1e-8, Hr, gr);
  ASSERT_EQ(Hr.rows(), 1);
  EXPECT_NEAR(Hr(0, 0), 2.0, 1e-12);
  EXPECT_NEAR(gr[0], 1.5, 1e-12);
  Eigen::MatrixXd A;
  Eigen::VectorXd e0;
  squareRootForm(Hr, gr, 1e-8, A, e0);
  EXPECT_NEAR((A.transpose() * A)(0, 0), 2.0, 1e-12);
  EXPECT_NEAR((A.transpose() * e0)[0], 1.5, 1e-12);
  // A singular direction is dropped.
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(2, 2);
  S(0, 0) = 5.0;
  squareRootForm(S, Eigen::VectorXd::Zero(2), 1e-8, A, e0);
  EXPECT_EQ(A.rows(), 1);
}

}  // namespace
}  // namespace vilog::kernel::test
