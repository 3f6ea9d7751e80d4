// A test sensor plugin, "test_world_probe" (modality 'W'), that keeps what a real plugin keeps
// across a world change (DESIGN.md, world frame changes), and nothing else:
//   - one offset per keyframe, `calib/<name>/dt/<kf>` (1-D, anchored at its keyframe), linked
//     to the previous keyframe's by a random-walk prior (modality 'P', on the newer keyframe;
//     the first one has a prior of its own), marginalised with its keyframe: plugin priors that
//     touch no nav block, in the window whenever a GNSS receiver aligns the heading;
//   - one point in world coordinates, `calib/<name>/world_point` (3-D Euclidean, no anchor),
//     with a weak prior (σ `point_sigma_m`, 'P', on no keyframe) at its initial value.
// onWorldTransform(T_new_old) re-expresses the point, p_new = T_new_old · p_old, and its prior's
// mean with it; the prior factor itself (a plugin's factor: the kernel cannot re-express it) is
// retired and replaced in the next emit(). That is in the window of the change when the probe
// emits after the aligning receiver (the config's order, as in the test); a plugin that emits
// before it has one solve with the stale prior, which, being the point's only factor, would
// pull the point back (onWorldTransform() has no batch to replace a factor in). The offsets live
// in no frame: a world change leaves them alone.
//
// report(): `<name>.world_point` [x, y, z] (the block now), `<name>.world_point_before`
// [x, y, z] (the block when the last world change came, or now), `<name>.world_transforms`
// [count], `<name>.world_T_new_old` [px, py, pz, qx, qy, qz, qw] (the changes composed),
// `<name>.offset_priors_at_transform` [count] (its keyframe priors in the window at the change).
//
// It consumes no data (a source serves only sensors with a stream, so the test gives it one:
// any measurement is ignored) and never holds a window back. It includes only the SDK.
#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vilog/pose.h"
#include "vilog/register_plugin.h"
#include "vilog/state_names.h"

namespace vilog_test {

using vilog::Factor;
using vilog::FactorId;
using vilog::KeyframeId;
using vilog::kNoKeyframe;
using vilog::Pose;

// e = (p − mean) / σ on a 3-D Euclidean block.
class PointPrior final : public Factor {
 public:
  PointPrior(std::string block, const Eigen::Vector3d& mean, double sigma)
      : Factor(vilog::modality::kPrior, kNoKeyframe, 3, {std::move(block)}),
        mean_(mean),
        sigma_(sigma) {}
  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override {
    for (int i = 0; i < 3; ++i) residuals[i] = (parameters[0][i] - mean_[i]) / sigma_;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) jacobians[0][3 * r + c] = r == c ? 1.0 / sigma_ : 0.0;
      }
    }
    return true;
  }

 private:
  Eigen::Vector3d mean_;
  double sigma_;
};

// e = (x − mean) / σ on a 1-D block (the first offset of a chain).
class OffsetPrior final : public Factor {
 public:
  OffsetPrior(std::string block, KeyframeId keyframe, double mean, double sigma)
      : Factor(vilog::modality::kPrior, keyframe, 1, {std::move(block)}),
        mean_(mean),
        sigma_(sigma) {}
  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override {
    residuals[0] = (parameters[0][0] - mean_) / sigma_;
    if (jacobians != nullptr && jacobians[0] != nullptr) jacobians[0][0] = 1.0 / sigma_;
    return true;
  }

 private:
  double mean_;
  double sigma_;
};

// e = (x_k − x_{k−1}) / σ, σ = random_walk · √Δt: the random walk between two offsets.
class OffsetRandomWalk final : public Factor {
 public:
  OffsetRandomWalk(std::string previous, std::string next, KeyframeId keyframe, double sigma)
      : Factor(vilog::modality::kPrior, keyframe, 1, {std::move(previous), std::move(next)}),
        sigma_(sigma) {}
  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override {
    residuals[0] = (parameters[1][0] - parameters[0][0]) / sigma_;
    if (jacobians != nullptr) {
      if (jacobians[0] != nullptr) jacobians[0][0] = -1.0 / sigma_;
      if (jacobians[1] != nullptr) jacobians[1][0] = 1.0 / sigma_;
    }
    return true;
  }

 private:
  double sigma_;
};

class WorldProbe final : public vilog::SensorPlugin {
 public:
  vilog::ParamSchema parameters() const override {
    using vilog::ParamSpec;
    return {
        ParamSpec::vector("point", 3, "initial world-frame point (the estimator's start frame)")
            .withDefault("[10.0, -5.0, 2.0]")
            .range(-1e6, 1e6)
            .unit("m"),
        ParamSpec::real("point_sigma_m", "σ of the weak prior on the point")
            .withDefault("100.0")
            .greaterThan(0.0)
            .unit("m"),
        ParamSpec::real("offset_sigma_s", "σ of the prior on the first offset")
            .withDefault("0.01")
            .greaterThan(0.0)
            .unit("s"),
        ParamSpec::real("offset_random_walk", "random walk of the offsets")
            .withDefault("0.001")
            .greaterThan(0.0)
            .unit("s/sqrt(s)"),
    };
  }

  void configure(const YAML::Node& params, const vilog::PluginContext& context) override {
    name_ = context.instance.empty() ? "probe" : context.instance;
    for (int i = 0; i < 3; ++i) point_mean_[i] = params["point"][i].as<double>();
    point_sigma_ = params["point_sigma_m"].as<double>();
    offset_sigma_ = params["offset_sigma_s"].as<double>();
    offset_random_walk_ = params["offset_random_walk"].as<double>();
  }

  vilog::Modality modality() const override { return 'W'; }

  void initialize(const vilog::SensorContext& context) override {
    context_ = context;
    if (!context.name.empty()) name_ = context.name;
    context_.states->create(pointBlock(), vilog::ManifoldKind::kEuclidean, 3, point_mean_.data(),
                            name_);
  }

  void consume(const vilog::MeasurementData&) override {}  // rides on a stream, uses none
  vilog::Timestamp readyUntil() const override { return vilog::kTimestampMax; }

  void emit(vilog::WindowBatch& batch) override {
    // The point's prior, at its mean in the current world frame.
    if (!point_prior_ || point_prior_stale_) {
      if (point_prior_) batch.retire(*point_prior_);
      point_prior_ =
          batch.add(std::make_shared<PointPrior>(pointBlock(), point_mean_, point_sigma_));
      point_prior_stale_ = false;
    }
    // One offset per keyframe newer than the chain's newest (a keyframe made between older
    // ones gets none), linked to the previous by the random walk.
    for (const vilog::KeyframeInfo& kf : context_.graph->keyframes()) {
      if (has_chain_ && kf.stamp <= last_stamp_) continue;
      const std::string block = vilog::state_names::timeOffsetAt(name_, kf.id);
      const double* previous = has_chain_ ? context_.states->find(last_block_) : nullptr;
      const double initial = previous != nullptr ? previous[0] : 0.0;
      context_.states->create(block, vilog::ManifoldKind::kEuclidean, 1, &initial, name_, kf.id);
      if (previous != nullptr) {
        const double dt_s = static_cast<double>(kf.stamp - last_stamp_) * 1e-9;
        offset_priors_.push_back(batch.add(std::make_shared<OffsetRandomWalk>(
            last_block_, block, kf.id, offset_random_walk_ * std::sqrt(dt_s))));
      } else {
        offset_priors_.push_back(
            batch.add(std::make_shared<OffsetPrior>(block, kf.id, 0.0, offset_sigma_)));
      }
      has_chain_ = true;
      last_stamp_ = kf.stamp;
      last_block_ = block;
    }
  }

  void onMarginalize(vilog::MarginalizationBatch& batch) override {
    const std::string block = vilog::state_names::timeOffsetAt(name_, batch.leaving());
    if (context_.states->find(block) != nullptr) batch.marginalize(block);
  }

  void onWorldTransform(const Pose& T_new_old) override {
    double* p = context_.states->find(pointBlock());
    point_before_ = Eigen::Vector3d(p[0], p[1], p[2]);
    const Eigen::Vector3d p_new = T_new_old * point_before_;
    for (int i = 0; i < 3; ++i) p[i] = p_new[i];
    point_mean_ = T_new_old * point_mean_;
    point_prior_stale_ = true;  // replaced in the next emit()
    T_total_ = T_new_old * T_total_;
    ++transforms_;
    offset_priors_at_transform_ = 0;
    for (FactorId id : offset_priors_) {
      if (context_.graph->isActive(id)) ++offset_priors_at_transform_;
    }
  }

  std::vector<vilog::ReportValue> report() const override {
    const double* p = context_.states->find(pointBlock());
    const Eigen::Vector3d now(p[0], p[1], p[2]);
    const Eigen::Vector3d before = transforms_ > 0 ? point_before_ : now;
    const Eigen::Quaterniond& q = T_total_.q;
    return {
        {name_ + ".world_point", {now.x(), now.y(), now.z()}},
        {name_ + ".world_point_before", {before.x(), before.y(), before.z()}},
        {name_ + ".world_transforms", {static_cast<double>(transforms_)}},
        {name_ + ".world_T_new_old",
         {T_total_.p.x(), T_total_.p.y(), T_total_.p.z(), q.x(), q.y(), q.z(), q.w()}},
        {name_ + ".offset_priors_at_transform", {static_cast<double>(offset_priors_at_transform_)}},
    };
  }

 private:
  std::string pointBlock() const { return "calib/" + name_ + "/world_point"; }

  std::string name_ = "probe";
  vilog::SensorContext context_;
  Eigen::Vector3d point_mean_ = Eigen::Vector3d::Zero();
  double point_sigma_ = 100.0, offset_sigma_ = 0.01, offset_random_walk_ = 0.001;
  std::optional<FactorId> point_prior_;
  bool point_prior_stale_ = false;
  std::vector<FactorId> offset_priors_;
  bool has_chain_ = false;
  vilog::Timestamp last_stamp_ = 0;
  std::string last_block_;
  Eigen::Vector3d point_before_ = Eigen::Vector3d::Zero();
  Pose T_total_;
  int transforms_ = 0;
  int offset_priors_at_transform_ = 0;
};

}  // namespace vilog_test

VILOG_REGISTER_PLUGIN(vilog_test::WorldProbe, "test_world_probe", "1.0.0",
                      "test plugin: a world-frame point and per-keyframe offsets across a world "
                      "change")
