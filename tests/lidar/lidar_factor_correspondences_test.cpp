// CorrespondenceBook: keys (keyframe i, point, keyframe j) fixed within a window and
// re-associated in the next; a culled key never comes back; a replacement retires its
// predecessor so the frame's N^all does not grow; at most N keys a pair, culled ones included.
// Then in the production graph manager with the chi2 policy: with the book, 4 then 2 outliers of
// a frame's 10 correspondences (60 % of N^all) degrade the frame; a plugin that re-associates
// culled keys brings them back (sticky culling undone) and dilutes N^all so that the same
// outliers (6 of 14) never fire the frame rule.
#include "correspondence_book.h"

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "graph_test_util.h"
#include "policy_chi2/chi2_policy.h"

namespace vilog::lidar {
namespace {

using Decision = CorrespondenceBook::Decision;

TEST(CorrespondenceBook, CulledKeysAreNeverReassociated) {
  CorrespondenceBook book(100);
  std::set<FactorId> active;
  FactorId next = 1;
  auto add = [&](const CorrespondenceKey& key) {
    const auto offer = book.offer(key);
    if (!offer.allowed()) return offer.decision;
    if (offer.retire) active.erase(*offer.retire);
    active.insert(next);
    book.commit(key, next++);
    return offer.decision;
  };
  auto isActive = [&](FactorId id) { return active.count(id) != 0; };
  const CorrespondenceKey a{5, 17, 4}, b{5, 18, 4}, c{5, 17, 3};
  book.sync(isActive);
  EXPECT_EQ(add(a), Decision::kNew);
  EXPECT_EQ(add(b), Decision::kNew);
  EXPECT_EQ(add(c), Decision::kNew) << "the same point against another keyframe is another key";
  EXPECT_EQ(add(a), Decision::kPending) << "one factor a key within a window";
  EXPECT_EQ(book.frameAll(5), 3u);

  // The policy culls b's factor.
  active.erase(*book.factorOf(b));
  book.sync(isActive);
  EXPECT_TRUE(book.isCulled(b));
  EXPECT_EQ(add(b), Decision::kCulled);
  EXPECT_THROW(book.commit(b, 99), std::logic_error);
  // a is re-associated: its old factor is retired for the new one.
  const FactorId old_a = *book.factorOf(a);
  const auto offer = book.offer(a);
  EXPECT_EQ(offer.decision, Decision::kReplace);
  ASSERT_TRUE(offer.retire.has_value());
  EXPECT_EQ(*offer.retire, old_a);
  EXPECT_EQ(add(a), Decision::kReplace);
  EXPECT_NE(*book.factorOf(a), old_a);
  EXPECT_EQ(book.activeCount(5), 2u);
  EXPECT_EQ(book.culledCount(5), 1u);
  EXPECT_EQ(book.frameAll(5), 3u) << "a replacement does not add to N^all";
  // Many windows later b is still refused.
  for (int w = 0; w < 5; ++w) {
    book.sync(isActive);
    EXPECT_EQ(add(b), Decision::kCulled);
    EXPECT_EQ(add(a), Decision::kReplace);
  }
  EXPECT_EQ(book.frameAll(5), 3u);
}

TEST(CorrespondenceBook, AtMostNKeysAPairCulledOnesIncluded) {
  CorrespondenceBook book(3);
  std::set<FactorId> active;
  FactorId next = 1;
  book.sync([&](FactorId id) { return active.count(id) != 0; });
  for (std::uint32_t p = 0; p < 3; ++p) {
    ASSERT_EQ(book.offer({8, p, 7}).decision, Decision::kNew);
    active.insert(next);
    book.commit({8, p, 7}, next++);
  }
  EXPECT_EQ(book.offer({8, 3, 7}).decision, Decision::kPairFull);
  EXPECT_EQ(book.offer({8, 3, 6}).decision, Decision::kNew) << "another pair of the frame";
  // Culling one does not free its slot for a fresh point.
  active.erase(*book.factorOf({8, 0, 7}));
  book.sync([&](FactorId id) { return active.count(id) != 0; });
  EXPECT_EQ(book.pairCount(8, 7), 3u);
  EXPECT_EQ(book.offer({8, 3, 7}).decision, Decision::kPairFull);
  EXPECT_THROW(CorrespondenceBook(0), std::invalid_argument);
}

TEST(CorrespondenceBook, ForgetsKeysOfKeyframesThatLeft) {
  CorrespondenceBook book(10);
  std::set<FactorId> active;
  book.sync([&](FactorId id) { return active.count(id) != 0; });
  FactorId next = 1;
  for (const CorrespondenceKey& k : {CorrespondenceKey{4, 0, 3}, CorrespondenceKey{5, 0, 3},
                                     CorrespondenceKey{5, 1, 4}, CorrespondenceKey{6, 0, 5}}) {
    active.insert(next);
    book.commit(k, next++);
  }
  // Keyframe 3 leaves: every key on it goes (their factors were marginalised, not culled).
  book.forgetUpTo(3);
  active.erase(1);
  active.erase(2);
  book.sync([&](FactorId id) { return active.count(id) != 0; });
  EXPECT_EQ(book.frameAll(4), 0u);
  EXPECT_EQ(book.frameAll(5), 1u);
  EXPECT_EQ(book.culledCount(5), 0u);
  EXPECT_EQ(book.frameAll(6), 1u);
}

// ---- In the graph manager, with the chi2 policy ----

using kernel::GraphOptions;
using kernel::WindowResult;
using kernel::test::AbsoluteFactor;
using kernel::test::GraphFixture;
using kernel::test::HookSensor;
using kernel::test::seconds;

// A point-to-plane stand-in: e = (x − shift) / σ on the key's own 1-D block (held at 0 by a
// tight prior), so the shift the association was made with decides its D.
class PlaneStandIn final : public Factor {
 public:
  PlaneStandIn(KeyframeId kf, std::string block, double shift)
      : Factor(modality::kLidar, kf, 1, {std::move(block)}), shift_(shift) {}
  bool evaluate(const double* const* p, double* r, double** J) const override {
    r[0] = (p[0][0] - shift_) / kSigma;
    if (J != nullptr && J[0] != nullptr) J[0][0] = 1.0 / kSigma;
    return true;
  }
  static constexpr double kSigma = 0.1;

 private:
  double shift_;
};

constexpr double kOutlier = 5.0;  // 50 σ: D = 2500, far above χ²(0.99, 1) = 6.63
constexpr int kKeys = 10;

// Records what the chi2 policy is given (the kernel's N^all of each L frame) and forwards.
class RecordingPolicy final : public ElasticPolicy {
 public:
  ParamSchema parameters() const override { return {}; }
  void configure(const YAML::Node&, const PluginContext&) override {}
  PolicyDecision decide(const std::vector<FactorResidual>& factors, const PolicyWindow& window) override {
    frame_all.clear();
    for (const auto& f : factors) {
      if (f.modality == modality::kLidar) frame_all[f.keyframe] = f.frame_all;
    }
    return chi2.decide(factors, window);
  }
  policies::ChiSquarePolicy chi2;
  std::map<KeyframeId, int> frame_all;
};

// A LiDAR plugin that re-associates its 10 correspondences of one keyframe every window; the
// shift of key k's association made in window w comes from the test's table.
class ReassociatingLidar {
 public:
  ReassociatingLidar(GraphFixture& fixture, bool use_book) : fixture_(fixture), use_book_(use_book) {
    sensor_ = fixture.addSensor("lidar0", modality::kLidar);
    sensor_->on_emit = [this](WindowBatch& batch) { emit(batch); };
  }
  std::function<double(int key, int window)> shift;
  KeyframeId keyframe = kNoKeyframe;
  CorrespondenceBook book{kKeys};
  std::map<int, FactorId> ids;  // key → its newest factor
  int offered = 0;              // factors handed to the graph in the last window

 private:
  void emit(WindowBatch& batch) {
    const auto& graph = *fixture_.graph;
    book.sync([&](FactorId id) { return graph.isActive(id); });
    offered = 0;
    for (int k = 0; k < kKeys; ++k) {
      const std::string block = "test/lidar0/" + std::to_string(k);
      if (!fixture_.states.contains(block)) {
        const double zero = 0.0;
        fixture_.states.create(block, ManifoldKind::kEuclidean, 1, &zero, "lidar0", keyframe);
        batch.add(std::make_shared<AbsoluteFactor>(modality::kPrior, keyframe, block, Eigen::VectorXd::Zero(1), 1e-4));
      }
      auto factor = std::make_shared<PlaneStandIn>(keyframe, block, shift(k, window_));
      const CorrespondenceKey key{keyframe, static_cast<std::uint32_t>(k), keyframe - 1};
      if (use_book_) {
        const auto offer = book.offer(key);
        if (!offer.allowed()) continue;
        if (offer.retire) batch.retire(*offer.retire);
        const FactorId id = batch.add(factor);
        book.commit(key, id);
        ids[k] = id;
      } else {
        // Naive: every key re-associated, the live predecessor retired.
        const auto old = ids.find(k);
        if (old != ids.end() && graph.isActive(old->second)) batch.retire(old->second);
        ids[k] = batch.add(factor);
      }
      ++offered;
    }
    ++window_;
  }

  GraphFixture& fixture_;
  bool use_book_;
  std::shared_ptr<HookSensor> sensor_;
  int window_ = 0;
};

GraphOptions graphOptions() {
  GraphOptions o;
  o.window = 10;
  o.keyframe.min_interval = 0;
  o.keyframe.max_interval = seconds(1.0);
  return o;
}

// Window 0 clean; window 1: keys 0–3 are outliers (40 %: culled, the frame stays); window 2:
// the re-associations of keys 0–3 would be consistent, keys 4 and 5 turn into outliers.
double outlierTable(int key, int window) {
  if (window == 1 && key < 4) return kOutlier;
  if (window >= 2 && (key == 4 || key == 5)) return kOutlier;
  return 0.0;
}

struct GraphRun {
  std::vector<WindowResult> windows;
  std::vector<int> lidar_before;  // L factors in the graph before culling, per window
};

GraphRun runWindows(GraphFixture& fixture, ReassociatingLidar& lidar, RecordingPolicy& policy, int n,
               std::vector<std::map<KeyframeId, int>>& frame_all) {
  GraphRun run;
  fixture.graph->scheduleKeyframe(seconds(0));
  fixture.graph->scheduleKeyframe(seconds(1));
  lidar.keyframe = fixture.graph->keyframes().back().id;
  for (int w = 0; w < n; ++w) {
    if (w > 0) fixture.graph->scheduleKeyframe(seconds(1 + w));
    run.windows.push_back(fixture.graph->solveWindow());
    const auto& before = run.windows.back().record.factors_before;
    run.lidar_before.push_back(before.count(modality::kLidar) ? before.at(modality::kLidar) : 0);
    frame_all.push_back(policy.frame_all);
  }
  return run;
}

TEST(CorrespondenceBookInGraph, CulledKeysStayOutAndTheFrameRuleFires) {
  auto policy = std::make_shared<RecordingPolicy>();
  GraphFixture fixture(graphOptions(), policy);
  ReassociatingLidar lidar(fixture, /*use_book=*/true);
  lidar.shift = outlierTable;
  std::vector<std::map<KeyframeId, int>> frame_all;
  const GraphRun run = runWindows(fixture, lidar, *policy, 3, frame_all);
  const KeyframeId kf = lidar.keyframe;
  // Window 1: the 4 outliers culled, the frame stays (4/10).
  EXPECT_EQ(run.lidar_before[1], kKeys);
  EXPECT_TRUE(run.windows[1].record.degraded.empty());
  EXPECT_EQ(frame_all[1].at(kf), kKeys);
  // Window 2: the culled keys are not offered again, the 6 survivors are replaced, N^all stays
  // 10 (the kernel's count and the book's agree); 2 more outliers make 6/10 > 50 %.
  EXPECT_EQ(lidar.offered, kKeys - 4);
  EXPECT_EQ(run.lidar_before[2], kKeys - 4);
  EXPECT_EQ(frame_all[2].at(kf), kKeys);
  EXPECT_EQ(lidar.book.culledCount(kf), 4u);
  ASSERT_EQ(run.windows[2].record.degraded.size(), 1u);
  EXPECT_EQ(run.windows[2].record.degraded[0], (DegradedPair{modality::kLidar, kf, "lidar0"}));
  EXPECT_TRUE(fixture.graph->isDegraded("lidar0", kf));
  for (const auto& [k, id] : lidar.ids) EXPECT_FALSE(fixture.graph->isActive(id)) << "key " << k;
}

TEST(CorrespondenceBookInGraph, WithoutTheBookReassociationUndoesCullingAndTheRuleNeverFires) {
  auto policy = std::make_shared<RecordingPolicy>();
  GraphFixture fixture(graphOptions(), policy);
  ReassociatingLidar lidar(fixture, /*use_book=*/false);
  lidar.shift = outlierTable;
  std::vector<std::map<KeyframeId, int>> frame_all;
  const GraphRun run = runWindows(fixture, lidar, *policy, 3, frame_all);
  const KeyframeId kf = lidar.keyframe;
  // The culled keys come back as new factors: sticky culling undone, N^all diluted to 14, and
  // the same 6 outliers are 6/14 < 50 %: the frame is never declared degraded.
  EXPECT_EQ(run.lidar_before[2], kKeys);
  EXPECT_EQ(frame_all[2].at(kf), kKeys + 4);
  EXPECT_TRUE(run.windows[2].record.degraded.empty());
  EXPECT_FALSE(fixture.graph->isDegraded("lidar0", kf));
}

}  // namespace
}  // namespace vilog::lidar
