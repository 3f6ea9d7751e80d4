#pragma once
// Test doubles for the graph manager: an IMU propagation service over a known trajectory, a
// numeric-Jacobian factor base, linear factors on Euclidean blocks, and a configurable sensor
// plugin whose behaviour each test sets through std::function hooks.
#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graph/graph_manager.h"
#include "graph/service_registry.h"
#include "state/state_registry.h"
#include "vilog/factor.h"
#include "vilog/sensor_plugin.h"
#include "vilog/services/imu_propagation.h"
#include "vilog/so3.h"
#include "vilog/state_names.h"

namespace vilog::kernel::test {

inline Timestamp seconds(double s) { return fromSeconds(s); }

/// A propagation service over a known smooth trajectory: p(t) = (t, 0.5 t, 0.1 t²), yaw 0.2 t
/// (and a small roll), v = dp/dt, biases (0.01, 0.02, 0.03)/(0.001, 0.002, 0.003); available
/// for t in [0, until].
class FakePropagation final : public ImuPropagation {
 public:
  explicit FakePropagation(Timestamp until) : until_(until) {}
  static Pose poseAt(double t) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.2 * t, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()));
    return Pose(Eigen::Vector3d(t, 0.5 * t, 0.1 * t * t), q);
  }
  bool navStateAt(Timestamp t, NavSample& out) const override {
    if (t < 0 || t > until_) return false;
    const double s = toSeconds(t);
    out.stamp = t;
    out.T_w_b = poseAt(s);
    out.v_w = Eigen::Vector3d(1.0, 0.5, 0.1);
    out.bias_accel = Eigen::Vector3d(0.01, 0.02, 0.03);
    out.bias_gyro = Eigen::Vector3d(0.001, 0.002, 0.003);
    ++calls;
    return true;
  }
  bool preintegrate(Timestamp, Timestamp, PreintegratedDelta&) const override { return false; }
  Timestamp coveredUntil() const override { return until_; }
  Timestamp until_;
  mutable int calls = 0;
};

/// A factor whose ambient Jacobians are central differences of residual() (rotations are
/// normalised inside, so the differences along the quaternion's ambient directions are
/// consistent with the SO(3) PlusJacobian).
class NumericFactor : public Factor {
 public:
  NumericFactor(Modality m, KeyframeId kf, int dim, std::vector<std::string> blocks,
                std::vector<int> sizes)
      : Factor(m, kf, dim, std::move(blocks)), sizes_(std::move(sizes)) {}
  virtual void residual(const std::vector<const double*>& x, Eigen::VectorXd& e) const = 0;

  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override {
    std::vector<const double*> x(parameters, parameters + sizes_.size());
    Eigen::VectorXd e(residualDim());
    residual(x, e);
    Eigen::Map<Eigen::VectorXd>(residuals, residualDim()) = e;
    if (jacobians == nullptr) return true;
    for (std::size_t i = 0; i < sizes_.size(); ++i) {
      if (jacobians[i] == nullptr) continue;
      std::vector<double> copy(parameters[i], parameters[i] + sizes_[i]);
      std::vector<const double*> xp = x;
      xp[i] = copy.data();
      for (int k = 0; k < sizes_[i]; ++k) {
        const double h = 1e-6;
        const double saved = copy[k];
        Eigen::VectorXd plus(residualDim()), minus(residualDim());
        copy[k] = saved + h;
        residual(xp, plus);
        copy[k] = saved - h;
        residual(xp, minus);
        copy[k] = saved;
        for (int r = 0; r < residualDim(); ++r) {
          jacobians[i][r * sizes_[i] + k] = (plus[r] - minus[r]) / (2 * h);
        }
      }
    }
    return true;
  }

 private:
  std::vector<int> sizes_;
};

/// e = ((x_b − x_a) − z) / σ on two R^n blocks (analytic Jacobians).
class OffsetFactor final : public Factor {
 public:
  OffsetFactor(Modality m, KeyframeId kf, std::string a, std::string b, Eigen::VectorXd z,
               double sigma)
      : Factor(m, kf, static_cast<int>(z.size()), {std::move(a), std::move(b)}),
        z_(std::move(z)),
        sigma_(sigma) {}
  bool evaluate(const double* const* p, double* r, double** J) const override {
    const int n = residualDim();
    for (int i = 0; i < n; ++i) r[i] = ((p[1][i] - p[0][i]) - z_[i]) / sigma_;
    for (int b = 0; b < 2; ++b) {
      if (J == nullptr || J[b] == nullptr) continue;
      for (int i = 0; i < n * n; ++i) J[b][i] = 0.0;
      for (int i = 0; i < n; ++i) J[b][i * n + i] = (b == 0 ? -1.0 : 1.0) / sigma_;
    }
    return true;
  }

 private:
  Eigen::VectorXd z_;
  double sigma_;
};

/// e = (x − z) / σ on one R^n block (analytic Jacobian).
class AbsoluteFactor final : public Factor {
 public:
  AbsoluteFactor(Modality m, KeyframeId kf, std::string a, Eigen::VectorXd z, double sigma)
      : Factor(m, kf, static_cast<int>(z.size()), {std::move(a)}), z_(std::move(z)), sigma_(sigma) {}
  bool evaluate(const double* const* p, double* r, double** J) const override {
    const int n = residualDim();
    for (int i = 0; i < n; ++i) r[i] = (p[0][i] - z_[i]) / sigma_;
    if (J != nullptr && J[0] != nullptr) {
      for (int i = 0; i < n * n; ++i) J[0][i] = 0.0;
      for (int i = 0; i < n; ++i) J[0][i * n + i] = 1.0 / sigma_;
    }
    return true;
  }

 private:
  Eigen::VectorXd z_;
  double sigma_;
};

/// A sensor plugin whose every call is a hook the test sets. Unset hooks do nothing.
class HookSensor final : public SensorPlugin {
 public:
  explicit HookSensor(Modality m) : modality_(m) {}
  ParamSchema parameters() const override { return {}; }
  void configure(const YAML::Node&, const PluginContext&) override {}
  Modality modality() const override { return modality_; }
  void initialize(const SensorContext& context) override {
    context_ = context;
    if (on_initialize) on_initialize(context);
  }
  void consume(const MeasurementData& m) override {
    ++consumed;
    if (on_consume) on_consume(m);
  }
  Timestamp readyUntil() const override { return ready_until; }
  void onKeyframe(const KeyframeInfo& k) override {
    keyframes_seen.push_back(k);
    if (on_keyframe) on_keyframe(k);
  }
  void emit(WindowBatch& batch) override {
    ++emits;
    if (on_emit) on_emit(batch);
  }
  void onMarginalize(MarginalizationBatch& batch) override {
    marginalized.push_back(batch.leaving());
    if (on_marginalize) on_marginalize(batch);
  }
  std::vector<ReportValue> report() const override { return report_values; }

  const SensorContext& context() const { return context_; }
  std::function<void(const SensorContext&)> on_initialize;
  std::function<void(const MeasurementData&)> on_consume;
  std::function<void(const KeyframeInfo&)> on_keyframe;
  std::function<void(WindowBatch&)> on_emit;
  std::function<void(MarginalizationBatch&)> on_marginalize;
  std::vector<KeyframeInfo> keyframes_seen;
  std::vector<KeyframeId> marginalized;
  std::vector<ReportValue> report_values;
  Timestamp ready_until = kTimestampMax;
  int emits = 0;
  int consumed = 0;

 private:
  Modality modality_;
  SensorContext context_;
};

/// A registry, services with a FakePropagation, and a graph manager over them.
struct GraphFixture {
  explicit GraphFixture(GraphOptions options, std::shared_ptr<ElasticPolicy> policy = nullptr,
                        Timestamp propagation_until = seconds(1000.0))
      : propagation(std::make_shared<FakePropagation>(propagation_until)) {
    services.offer(ImuPropagation::kName, propagation);
    graph = std::make_unique<GraphManager>(states, services, std::move(options), std::move(policy));
  }
  std::shared_ptr<HookSensor> addSensor(const std::string& name, Modality m) {
    auto sensor = std::make_shared<HookSensor>(m);
    sensor->initialize(SensorContext{name, &states, graph.get(), &services, nullptr});
    graph->addSensor(name, sensor);
    return sensor;
  }
  StateRegistryImpl states;
  ServiceRegistryImpl services;
  std::shared_ptr<FakePropagation> propagation;
  std::unique_ptr<GraphManager> graph;
};

}  // namespace vilog::kernel::test
