// The two-stage solve with a policy: removals are applied and sticky, IMU and prior removals
// are refused, and the WindowRecord counts factors per modality before and after culling, the
// degraded pairs and the topology of the newest keyframe.
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "graph_test_util.h"

namespace vilog::kernel::test {
namespace {

class FakePolicy final : public ElasticPolicy {
 public:
  ParamSchema parameters() const override { return {}; }
  void configure(const YAML::Node&, const PluginContext&) override {}
  PolicyDecision decide(const std::vector<FactorResidual>& factors,
                        const PolicyWindow& window) override {
    seen.push_back(factors);
    windows.push_back(window);
    return hook ? hook(factors, window) : PolicyDecision{};
  }
  std::function<PolicyDecision(const std::vector<FactorResidual>&, const PolicyWindow&)> hook;
  std::vector<std::vector<FactorResidual>> seen;
  std::vector<PolicyWindow> windows;
};

std::string own(KeyframeId kf) { return "test/" + std::to_string(kf) + "/x"; }

struct PolicySetup {
  PolicySetup() : policy(std::make_shared<FakePolicy>()), fixture(makeOptions(), policy) {
    imu = fixture.addSensor("imu0", modality::kImu);
    gnss = fixture.addSensor("gnss0", modality::kGnss);
    imu->on_keyframe = [this](const KeyframeInfo& k) {
      const Eigen::Vector3d v = Eigen::Vector3d::Constant(0.5 * k.id);
      fixture.states.create(own(k.id), ManifoldKind::kEuclidean, 3, v.data(), "imu0", k.id);
    };
    imu->on_emit = [this](WindowBatch& batch) {
      for (const KeyframeInfo& k : fixture.graph->keyframes()) {
        if (k.id <= imu_emitted) continue;
        if (k.id > 0) {
          imu_ids[k.id] = batch.add(std::make_shared<OffsetFactor>(
              modality::kImu, k.id, own(k.id - 1), own(k.id), Eigen::Vector3d::Constant(1.0),
              0.1));
        }
        imu_emitted = k.id;
      }
    };
    gnss->on_emit = [this](WindowBatch& batch) {
      if (readd) {
        readd_id = batch.add(readd);
        readd = nullptr;
      }
      for (const KeyframeInfo& k : fixture.graph->keyframes()) {
        if (k.id <= gnss_emitted) continue;
        auto factor = std::make_shared<AbsoluteFactor>(
            modality::kGnss, k.id, own(k.id), Eigen::Vector3d::Constant(1.0 * k.id + 0.3 * (k.id % 2)), 0.5);
        gnss_factors[k.id] = factor;
        gnss_ids[k.id] = batch.add(factor);
        gnss_emitted = k.id;
      }
    };
  }
  static GraphOptions makeOptions() {
    GraphOptions options;
    options.window = 3;
    options.keyframe.min_interval = 0;
    options.keyframe.max_interval = seconds(1.0);
    return options;
  }
  WindowResult step(int k) {
    fixture.graph->scheduleKeyframe(seconds(k));
    return fixture.graph->solveWindow();
  }
  std::shared_ptr<FakePolicy> policy;
  GraphFixture fixture;
  std::shared_ptr<HookSensor> imu;
  std::shared_ptr<HookSensor> gnss;
  KeyframeId imu_emitted = kNoKeyframe;
  KeyframeId gnss_emitted = kNoKeyframe;
  std::map<KeyframeId, FactorId> imu_ids;
  std::map<KeyframeId, FactorId> gnss_ids;
  std::map<KeyframeId, std::shared_ptr<const Factor>> gnss_factors;
  std::shared_ptr<const Factor> readd;
  FactorId readd_id = 0;
};

TEST(PolicyIntegration, CullsStickyRefusesImuAndPriorAndRecords) {
  PolicySetup s;
  GraphManager& graph = *s.fixture.graph;
  for (int k = 0; k < 4; ++k) {
    const WindowResult r = s.step(k);
    EXPECT_EQ(r.record.topology, k == 0 ? "G" : "IG") << "window " << k;
  }
  // Window 3 marginalised keyframe 0: a prior exists.
  ASSERT_EQ(graph.priorIds().size(), 1u);

  // Window 4 (keyframes 1..4): remove the newest GNSS factor, an IMU factor and the prior.
  const KeyframeId newest = 4;
  double expected_d2 = -1.0;
  s.policy->hook = [&](const std::vector<FactorResidual>& factors, const PolicyWindow& w) {
    // D of the newest GNSS factor, from the first-stage estimate: ‖(x − z)/σ‖².
    const double* x = s.fixture.states.find(own(newest));
    expected_d2 = 0.0;
    for (int i = 0; i < 3; ++i) expected_d2 += std::pow((x[i] - 4.0) / 0.5, 2);
    PolicyDecision d;
    for (const FactorResidual& f : factors) {
      if (f.modality == modality::kGnss && f.keyframe == newest) d.remove.push_back(f.id);
      if (f.modality == modality::kImu && f.keyframe == newest) d.remove.push_back(f.id);
      if (f.modality == modality::kPrior) d.remove.push_back(f.id);
    }
    d.degraded.push_back({modality::kGnss, newest});
    return d;
  };
  const WindowResult r4 = s.step(4);
  const WindowRecord& rec = r4.record;
  // What the policy saw: D of a GNSS factor equals ‖(x − z)/σ‖² at the first-stage estimate.
  const auto& seen = s.policy->seen.back();
  bool found = false;
  for (const FactorResidual& f : seen) {
    if (f.id != s.gnss_ids.at(newest)) continue;
    found = true;
    EXPECT_EQ(f.dim, 3);
    EXPECT_EQ(f.stamp, seconds(4));
    EXPECT_NEAR(f.d2, expected_d2, 1e-12 * (1.0 + expected_d2));
    EXPECT_GT(f.d2, 1e-6);
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(s.policy->windows.back().index, 4);

  EXPECT_FALSE(graph.isActive(s.gnss_ids.at(newest)));
  EXPECT_TRUE(graph.isActive(s.imu_ids.at(newest)));  // refused
  // Before: G on keyframes 1..4, I on (1,2), (2,3), (3,4), one prior.
  EXPECT_EQ(rec.factors_before.at(modality::kGnss), 4);
  EXPECT_EQ(rec.factors_before.at(modality::kImu), 3);
  EXPECT_EQ(rec.factors_before.at(modality::kPrior), 1);
  EXPECT_EQ(rec.factors_after.at(modality::kGnss), 3);
  EXPECT_EQ(rec.factors_after.at(modality::kImu), 3);
  EXPECT_EQ(rec.factors_after.at(modality::kPrior), 1);
  ASSERT_EQ(rec.degraded.size(), 1u);
  EXPECT_EQ(rec.degraded[0], (DegradedPair{modality::kGnss, newest, "gnss0"}));
  EXPECT_EQ(rec.topology, "I");  // G on the newest keyframe was culled
  EXPECT_EQ(rec.index, 4);
  EXPECT_EQ(rec.newest.id, newest);
  EXPECT_EQ(rec.calib_rank, -1);  // no calibration block

  // Window 5: the plugin offers the culled factor again: refused, it never comes back.
  s.policy->hook = nullptr;
  s.readd = s.gnss_factors.at(newest);
  const WindowResult r5 = s.step(5);
  EXPECT_NE(s.readd_id, 0u);
  EXPECT_FALSE(graph.isActive(s.readd_id));
  // Keyframes 2..5 before culling: G on 2, 3, 5 (4's stays culled).
  EXPECT_EQ(r5.record.factors_before.at(modality::kGnss), 3);
  EXPECT_EQ(r5.record.topology, "IG");
  EXPECT_TRUE(r5.record.degraded.empty());
}

}  // namespace
}  // namespace vilog::kernel::test
