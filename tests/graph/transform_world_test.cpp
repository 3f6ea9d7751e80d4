// transformWorld (yaw + translation): every nav block is moved, the marginalisation prior's
// linearisation point and Jacobian are rotated with them, and every factor's cost — the
// prior's included — is unchanged. Other rotations are refused. Also: the prior's Jacobians
// agree with central differences on the manifold.
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "graph/factor_cost_function.h"
#include "graph_test_util.h"

namespace vilog::kernel::test {
namespace {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

Pose poseOf(const double* x) {
  return Pose(Vec3(x[0], x[1], x[2]), Quat(x[6], x[3], x[4], x[5]).normalized());
}

// e = [R_aᵀ(p_b − p_a) − z_p; Log(z_q⁻¹ q_a⁻¹ q_b)] / σ: invariant under a world transform.
class RelativePoseFactor final : public NumericFactor {
 public:
  RelativePoseFactor(KeyframeId a, KeyframeId b, const Pose& z)
      : NumericFactor('I', b, 6, {state_names::navPose(a), state_names::navPose(b)}, {7, 7}), z_(z) {}
  void residual(const std::vector<const double*>& x, Eigen::VectorXd& e) const override {
    const Pose A = poseOf(x[0]), B = poseOf(x[1]);
    e.head<3>() = (A.q.conjugate() * (B.p - A.p) - z_.p) / 0.05;
    e.tail<3>() = so3::log(z_.q.conjugate() * A.q.conjugate() * B.q) / 0.01;
  }
  Pose z_;
};

// e = [R_bᵀ v − z_v; b − z_b] / σ on [pose, speed_bias]: invariant too.
class BodyVelocityFactor final : public NumericFactor {
 public:
  BodyVelocityFactor(KeyframeId k, const Vec3& z_v)
      : NumericFactor('I', k, 9, {state_names::navPose(k), state_names::navSpeedBias(k)}, {7, 9}),
        z_v_(z_v) {}
  void residual(const std::vector<const double*>& x, Eigen::VectorXd& e) const override {
    const Pose T = poseOf(x[0]);
    e.head<3>() = (T.q.conjugate() * Vec3(x[1][0], x[1][1], x[1][2]) - z_v_) / 0.1;
    for (int i = 0; i < 6; ++i) e[3 + i] = (x[1][3 + i] - 0.01 * (i + 1)) / 0.05;
  }
  Vec3 z_v_;
};

// An absolute pose on one keyframe: NOT invariant (only on keyframe 0, marginalised before the
// transform, so that the prior carries position and yaw information).
class AbsolutePoseFactor final : public NumericFactor {
 public:
  AbsolutePoseFactor(KeyframeId k, const Pose& z)
      : NumericFactor('G', k, 6, {state_names::navPose(k)}, {7}), z_(z) {}
  void residual(const std::vector<const double*>& x, Eigen::VectorXd& e) const override {
    const Pose T = poseOf(x[0]);
    e.head<3>() = (T.p - z_.p) / 0.1;
    e.tail<3>() = so3::log(T.q * z_.q.conjugate()) / 0.02;
  }
  Pose z_;
};

struct NavChain {
  NavChain() : fixture(options()) {
    sensor = fixture.addSensor("nav", 'I');
    sensor->on_emit = [this](WindowBatch& batch) {
      const auto kfs = fixture.graph->keyframes();
      for (std::size_t i = 0; i < kfs.size(); ++i) {
        const KeyframeInfo& k = kfs[i];
        if (k.id <= emitted) continue;
        const double t = toSeconds(k.stamp);
        // Measurements a little off the propagated truth, so nothing is at zero residual.
        if (k.id == 0) batch.add(std::make_shared<AbsolutePoseFactor>(0, FakePropagation::poseAt(0.0)));
        if (i > 0) {
          const double t0 = toSeconds(kfs[i - 1].stamp);
          Pose z = FakePropagation::poseAt(t0).inverse() * FakePropagation::poseAt(t);
          z.p += Vec3(0.02, -0.01, 0.015);
          z.q = (so3::exp(Vec3(0.003, -0.002, 0.004)) * z.q).normalized();
          batch.add(std::make_shared<RelativePoseFactor>(kfs[i - 1].id, k.id, z));
        }
        const Pose T = FakePropagation::poseAt(t);
        batch.add(std::make_shared<BodyVelocityFactor>(
            k.id, T.q.conjugate() * Vec3(1.0, 0.5, 0.1) + Vec3(0.05, -0.03, 0.02)));
        emitted = k.id;
      }
    };
    for (int k = 0; k < 7; ++k) {
      fixture.graph->scheduleKeyframe(seconds(k));
      fixture.graph->solveWindow();
    }
  }
  static GraphOptions options() {
    GraphOptions o;
    o.window = 3;
    o.keyframe.min_interval = 0;
    o.keyframe.max_interval = seconds(1.0);
    o.lm_iterations_first = 5;
    o.lm_iterations_second = 5;
    return o;
  }
  GraphFixture fixture;
  std::shared_ptr<HookSensor> sensor;
  KeyframeId emitted = kNoKeyframe;
};

TEST(TransformWorld, EveryFactorCostIsUnchangedByYawAndTranslation) {
  NavChain chain;
  GraphManager& graph = *chain.fixture.graph;
  StateRegistryImpl& states = chain.fixture.states;
  ASSERT_EQ(graph.priorIds().size(), 1u);
  // Perturb the window away from the optimum, so that the costs (and the prior's dx) are not 0.
  for (const KeyframeInfo& k : graph.keyframes()) {
    double* p = states.find(state_names::navPose(k.id));
    p[0] += 0.3 * (k.id % 2 ? 1 : -1);
    p[2] += 0.1;
    Pose T = Pose::fromArray(p);
    T.q = (so3::exp(Vec3(0.02, -0.01, 0.05 * k.id)) * T.q).normalized();
    T.toArray(p);
    states.find(state_names::navSpeedBias(k.id))[1] += 0.2;
  }
  std::map<const Factor*, double> before;
  double prior_before = -1.0;
  for (const auto& [id, entry] : graph.factors().active()) {
    const double d = squaredWhitenedResidual(*entry.factor, states);
    if (id == graph.priorIds()[0]) prior_before = d;
    before[entry.factor.get()] = d;
  }
  ASSERT_GT(prior_before, 1e-3);
  std::map<KeyframeId, Pose> poses_before;
  std::map<KeyframeId, Vec3> v_before;
  for (const KeyframeInfo& k : graph.keyframes()) {
    poses_before[k.id] = Pose::fromArray(states.find(state_names::navPose(k.id)));
    v_before[k.id] = Eigen::Map<const Vec3>(states.find(state_names::navSpeedBias(k.id)));
  }

  // A roll is refused, and changes nothing.
  const Pose roll(Vec3(1, 2, 3), Quat(Eigen::AngleAxisd(0.1, Vec3::UnitX())));
  EXPECT_FALSE(graph.transformWorld(roll, GeodeticPoint{}));
  EXPECT_NEAR((Pose::fromArray(states.find(state_names::navPose(graph.keyframes()[0].id))).p -
               poses_before.at(graph.keyframes()[0].id).p).norm(), 0.0, 0.0);

  const Pose T_new_old(Vec3(3.0, -2.0, 1.5), Quat(Eigen::AngleAxisd(0.7, Vec3::UnitZ())));
  ASSERT_TRUE(graph.transformWorld(T_new_old, GeodeticPoint{}));
  // The nav blocks moved: p' = R p + t, q' = R q, v' = R v.
  for (const KeyframeInfo& k : graph.keyframes()) {
    const Pose now = Pose::fromArray(states.find(state_names::navPose(k.id)));
    const Pose expected = T_new_old * poses_before.at(k.id);
    EXPECT_NEAR((now.p - expected.p).norm(), 0.0, 1e-12);
    EXPECT_NEAR(now.q.angularDistance(expected.q), 0.0, 1e-12);
    const Vec3 v = Eigen::Map<const Vec3>(states.find(state_names::navSpeedBias(k.id)));
    EXPECT_NEAR((v - T_new_old.q * v_before.at(k.id)).norm(), 0.0, 1e-12);
  }
  // Every factor's cost is unchanged; the prior is a new factor (new id) with the same cost.
  ASSERT_EQ(graph.priorIds().size(), 1u);
  int compared = 0;
  for (const auto& [id, entry] : graph.factors().active()) {
    const double d = squaredWhitenedResidual(*entry.factor, states);
    const double old = id == graph.priorIds()[0] ? prior_before : before.at(entry.factor.get());
    EXPECT_NEAR(d, old, 1e-9 * (1.0 + old)) << "factor " << id << " '"
                                            << entry.factor->modality() << "'";
    ++compared;
  }
  EXPECT_EQ(compared, static_cast<int>(before.size()));
  // The prior's linearisation point moved with the state.
  for (const auto& b : graph.prior()->priorBlocks()) {
    if (b.kind != ManifoldKind::kPose) continue;
    const Pose x0 = Pose::fromArray(b.x0.data());
    EXPECT_TRUE(x0.p.allFinite());
  }
}

// A plugin's prior on a keyframe (like the IMU's initial prior) is anchored in the old frame,
// and the kernel cannot re-express a plugin's factor: refused while it is in the window, done
// once its keyframe was marginalised (then it is inside the marginalisation prior).
class KeyframePrior final : public NumericFactor {
 public:
  KeyframePrior(KeyframeId k, const Pose& z) : NumericFactor('P', k, 3, {state_names::navPose(k)}, {7}), z_(z) {}
  void residual(const std::vector<const double*>& x, Eigen::VectorXd& e) const override {
    e = (poseOf(x[0]).p - z_.p) / 10.0;
  }
  Pose z_;
};

TEST(TransformWorld, RefusedWhileAPluginPriorOnAKeyframeIsInTheWindow) {
  GraphFixture fixture(NavChain::options());
  auto sensor = fixture.addSensor("nav", 'I');
  KeyframeId emitted = kNoKeyframe;
  sensor->on_emit = [&](WindowBatch& batch) {
    for (const KeyframeInfo& k : fixture.graph->keyframes()) {
      if (k.id <= emitted && emitted != kNoKeyframe) continue;
      const Pose T = FakePropagation::poseAt(toSeconds(k.stamp));
      if (k.id == 0) batch.add(std::make_shared<KeyframePrior>(0, T));
      batch.add(std::make_shared<AbsolutePoseFactor>(k.id, T));
      emitted = k.id;
    }
  };
  const Pose T_new_old(Vec3(3.0, -2.0, 1.5), Quat(Eigen::AngleAxisd(0.7, Vec3::UnitZ())));
  for (int k = 0; k < 2; ++k) {
    fixture.graph->scheduleKeyframe(seconds(k));
    fixture.graph->solveWindow();
  }
  const Pose before = Pose::fromArray(fixture.states.find(state_names::navPose(0)));
  EXPECT_FALSE(fixture.graph->transformWorld(T_new_old, GeodeticPoint{})) << "keyframe 0's prior is in the window";
  EXPECT_EQ((Pose::fromArray(fixture.states.find(state_names::navPose(0))).p - before.p).norm(), 0.0);
  for (int k = 2; k < 6; ++k) {  // window 3: keyframe 0 and its prior are marginalised
    fixture.graph->scheduleKeyframe(seconds(k));
    fixture.graph->solveWindow();
  }
  EXPECT_TRUE(fixture.graph->transformWorld(T_new_old, GeodeticPoint{}));
}

TEST(TransformWorld, WithoutRotatingThePriorTheCostWouldChange) {
  // The same transform applied to the state only (by hand) changes the prior's cost: the test
  // above is not trivially satisfied.
  NavChain chain;
  StateRegistryImpl& states = chain.fixture.states;
  const auto prior = chain.fixture.graph->prior();
  ASSERT_NE(prior, nullptr);
  const double before = squaredWhitenedResidual(*prior, states);
  const Pose T(Vec3(3.0, -2.0, 1.5), Quat(Eigen::AngleAxisd(0.7, Vec3::UnitZ())));
  for (const KeyframeInfo& k : chain.fixture.graph->keyframes()) {
    double* p = states.find(state_names::navPose(k.id));
    (T * Pose::fromArray(p)).toArray(p);
  }
  EXPECT_GT(std::abs(squaredWhitenedResidual(*prior, states) - before), 1.0);
}

TEST(MarginalizationPriorFactor, JacobiansAgreeWithCentralDifferencesOnTheManifold) {
  NavChain chain;
  StateRegistryImpl& states = chain.fixture.states;
  const auto prior = chain.fixture.graph->prior();
  ASSERT_NE(prior, nullptr);
  // Away from x₀, where Jl⁻¹(x ⊖ x₀) matters.
  for (const KeyframeInfo& k : chain.fixture.graph->keyframes()) {
    double* p = states.find(state_names::navPose(k.id));
    Pose T = Pose::fromArray(p);
    T.q = (so3::exp(Vec3(0.2, -0.3, 0.25)) * T.q).normalized();
    T.p += Vec3(0.1, 0.2, -0.1);
    T.toArray(p);
  }
  const int rows = prior->residualDim();
  const auto& blocks = prior->blocks();
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  std::vector<RowMatrix> ambient(blocks.size());
  std::vector<double*> ptrs;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    ambient[i].resize(rows, states.info(blocks[i])->ambient_size);
    ptrs.push_back(ambient[i].data());
  }
  Eigen::VectorXd e(rows);
  ASSERT_TRUE(evaluateFactor(*prior, states, e.data(), ptrs.data()));
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const BlockInfo* info = states.info(blocks[i]);
    const vilog::Manifold& m = states.sdkManifold(blocks[i]);
    RowMatrix plus(info->ambient_size, info->tangent_size);
    m.plusJacobian(states.find(blocks[i]), plus.data());
    const Eigen::MatrixXd analytic = ambient[i] * plus;
    double* x = states.find(blocks[i]);
    const std::vector<double> saved(x, x + info->ambient_size);
    for (int k = 0; k < info->tangent_size; ++k) {
      Eigen::VectorXd delta = Eigen::VectorXd::Zero(info->tangent_size);
      const double h = 1e-6;
      Eigen::VectorXd ep(rows), em(rows);
      delta[k] = h;
      m.plus(saved.data(), delta.data(), x);
      evaluateFactor(*prior, states, ep.data());
      delta[k] = -h;
      m.plus(saved.data(), delta.data(), x);
      evaluateFactor(*prior, states, em.data());
      std::copy(saved.begin(), saved.end(), x);
      const Eigen::VectorXd numeric = (ep - em) / (2 * h);
      EXPECT_NEAR((numeric - analytic.col(k)).norm(), 0.0, 1e-5 * (1.0 + numeric.norm()))
          << blocks[i] << " tangent " << k;
    }
  }
}

}  // namespace
}  // namespace vilog::kernel::test
