// A GNSS sensor the conformance tests build in several variants, each with one deliberate fault
// in the factors it emits that the kit's sensor checks must find (compile definitions, see
// CMakeLists.txt). It is the in-tree GNSS plugin (its object library) behind a proxy that
// rewrites what it hands over:
//   VILOG_BROKEN_FLIPPED_JACOBIAN   the Jacobian of each factor's first block has its sign flipped;
//   VILOG_BROKEN_NAN_RESIDUAL       the first residual entry is NaN;
//   VILOG_BROKEN_RANDOM_RESIDUAL    each factor adds an offset of 1 to 2 σ drawn with
//                                   std::random_device when it is made (constant for the
//                                   factor: its Jacobians stay right);
//   VILOG_BROKEN_MARGINALISED_BLOCK after a keyframe with a fix left the window, hands over a copy
//                                   of that fix's factor once more (on the marginalised block);
//   VILOG_BROKEN_READY_GOES_BACK    readyUntil() answers 1 s before its newest fix once, after
//                                   its 10th fix (what it had answered was later);
//   VILOG_BROKEN_TRUSTS_INPUT       a fix with a non-finite value is not checked: from then on
//                                   every factor it hands over carries that value (NaN residual);
//   VILOG_BROKEN_THROWS_ON_OLD_STAMP  a fix whose stamp goes back throws std::logic_error (not
//                                   the InputError a bad measurement calls for);
//   none of them                    a correct sensor ("conformance_sensor_good").
// Its plugin name is VILOG_BROKEN_NAME: a fixture names it instead of `gnss` and reads the GNSS
// stream from a data set (the folder source), since the simulator serves only the in-tree names.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <memory>
#include <random>
#include <utility>
#include <vector>

#include "gnss_plugin.h"
#include "vilog/register_plugin.h"

namespace vilog::conformance_test {

class FaultyFactor final : public Factor {
 public:
  explicit FaultyFactor(std::shared_ptr<const Factor> inner, double poison = 0.0)
      : Factor(inner->modality(), inner->keyframe(), inner->residualDim(), inner->blocks()),
        inner_(std::move(inner)),
        poison_(poison) {
#ifdef VILOG_BROKEN_RANDOM_RESIDUAL
    std::random_device device;
    std::uniform_real_distribution<double> offset(1.0, 2.0);
    offset_ = offset(device);
#endif
  }

  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override {
    if (!inner_->evaluate(parameters, residuals, jacobians)) return false;
#ifdef VILOG_BROKEN_FLIPPED_JACOBIAN
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      // The pose block (7 ambient columns) of a GNSS factor.
      for (int k = 0; k < residualDim() * 7; ++k) jacobians[0][k] = -jacobians[0][k];
    }
#endif
#ifdef VILOG_BROKEN_NAN_RESIDUAL
    residuals[0] = std::numeric_limits<double>::quiet_NaN();
#endif
#ifdef VILOG_BROKEN_RANDOM_RESIDUAL
    for (int i = 0; i < residualDim(); ++i) residuals[i] += offset_;
#endif
    residuals[0] += poison_;  // 0, or the non-finite value a trusting sensor took in
    return true;
  }

 private:
  std::shared_ptr<const Factor> inner_;
  double offset_ = 0.0;
  double poison_ = 0.0;
};

// The batch the GNSS plugin emits into: each factor goes on wrapped (GNSS factors: the fault;
// its lever-arm prior, when it estimates one, unchanged).
class RewritingBatch final : public WindowBatch {
 public:
  RewritingBatch(WindowBatch& inner, std::vector<std::shared_ptr<const Factor>>& handed,
                 double poison)
      : inner_(inner), handed_(handed), poison_(poison) {}
  FactorId add(std::shared_ptr<const Factor> factor) override {
    if (factor && factor->modality() == modality::kGnss) {
      factor = std::make_shared<FaultyFactor>(std::move(factor), poison_);
    }
    handed_.push_back(factor);
    return inner_.add(std::move(factor));
  }
  void retire(FactorId id) override { inner_.retire(id); }

 private:
  WindowBatch& inner_;
  std::vector<std::shared_ptr<const Factor>>& handed_;
  double poison_ = 0.0;
};

class BrokenSensor final : public SensorPlugin {
 public:
  ParamSchema parameters() const override { return gnss_.parameters(); }
  std::string exampleParameters() const override { return gnss_.exampleParameters(); }
  void configure(const YAML::Node& params, const PluginContext& context) override {
    gnss_.configure(params, context);
  }
  Modality modality() const override { return gnss_.modality(); }
  void initialize(const SensorContext& context) override { gnss_.initialize(context); }
  void consume(const MeasurementData& measurement) override {
    if (const auto* fix = std::get_if<GnssFix>(&measurement)) {
#ifdef VILOG_BROKEN_TRUSTS_INPUT
      for (double v : {fix->lat_deg, fix->lon_deg, fix->h_m}) {
        if (!std::isfinite(v)) poison_ = v;
      }
#endif
#ifdef VILOG_BROKEN_THROWS_ON_OLD_STAMP
      if (fixes_ > 0 && fix->stamp < last_stamp_) throw std::logic_error("stamps must increase");
#endif
      last_stamp_ = std::max(last_stamp_, fix->stamp);
      ++fixes_;
    }
    gnss_.consume(measurement);
  }
  Timestamp readyUntil() const override {
    const Timestamp ready = gnss_.readyUntil();
#ifdef VILOG_BROKEN_READY_GOES_BACK
    if (fixes_ == 10 && !went_back_) {
      went_back_ = true;
      return std::min(ready, last_stamp_) - fromSeconds(1.0);  // 1 s before the newest fix
    }
#endif
    return ready;
  }
  Timestamp expectedGap() const override { return gnss_.expectedGap(); }
  void onWorldTransform(const Pose& T_new_old) override { gnss_.onWorldTransform(T_new_old); }
  void onKeyframe(const KeyframeInfo& keyframe) override { gnss_.onKeyframe(keyframe); }
  void emit(WindowBatch& batch) override {
    RewritingBatch rewriting(batch, handed_, poison_);
    gnss_.emit(rewriting);
#ifdef VILOG_BROKEN_MARGINALISED_BLOCK
    if (left_ && !repeated_) {
      repeated_ = true;
      batch.add(std::make_shared<FaultyFactor>(left_));
    }
#endif
  }
  void onMarginalize(MarginalizationBatch& batch) override {
    gnss_.onMarginalize(batch);
    for (const std::shared_ptr<const Factor>& f : handed_) {
      if (f->keyframe() == batch.leaving() && f->modality() == modality::kGnss) left_ = f;
    }
  }
  std::vector<ReportValue> report() const override { return gnss_.report(); }

 private:
  gnss::GnssPlugin gnss_;
  std::vector<std::shared_ptr<const Factor>> handed_;
  std::shared_ptr<const Factor> left_;
  bool repeated_ = false;
  double poison_ = 0.0;
  int fixes_ = 0;
  Timestamp last_stamp_ = 0;
  mutable bool went_back_ = false;
};

}  // namespace vilog::conformance_test

VILOG_REGISTER_PLUGIN(vilog::conformance_test::BrokenSensor, VILOG_BROKEN_NAME, "0.0.1",
                      "the GNSS plugin with one deliberate fault (conformance tests)")
