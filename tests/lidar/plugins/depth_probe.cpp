// A test sensor plugin, "test_depth_probe" (modality 'D'), that does what a camera would do with
// the depth service (DESIGN.md, services) and nothing else: it looks the `depth_provider` up
// when first needed (its first emit() with a keyframe to ask about, not in initialize()), and
// asks it about one keyframe per window, the one `keyframes_back` before the newest (its
// LiDAR map is de-skewed by then, the current T_b_l applies), along a grid of rays from
// `origin_b` (a camera's place in b) through `rows` × `columns` pixels of a pinhole camera
// looking along `forward_b` (with `down_b` its image's down), `fov_deg` wide and as many
// degrees tall per pixel. Every ray asked goes into the CSV file `out`:
//   keyframe,stamp_ns,ox,oy,oz,dx,dy,dz,answered,depth_m,sigma_m,nx,ny,nz,support
// Once a keyframe it asked about has left the window (marginalised), it asks again along the
// rays answered for it then.
// report(): `<name>.provider_found` [0/1], `<name>.rays` [count], `<name>.answered` [count],
// `<name>.asked_after_leaving` [count], `<name>.answered_after_leaving` [count].
// It consumes no data (the simulator serves it a stream of a GNSS kind, ignored), never holds
// a window back and emits no factor. It includes only the SDK.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "vilog/register_plugin.h"
#include "vilog/services/depth_provider.h"

namespace vilog_test {

class DepthProbe final : public vilog::SensorPlugin {
 public:
  vilog::ParamSchema parameters() const override {
    using vilog::ParamSpec;
    return {
        ParamSpec::string("out", "CSV file the rays and answers are written to").required(),
        ParamSpec::vector("origin_b", 3, "the rays' origin in b").withDefault("[0.0, 0.0, 0.0]").unit("m"),
        ParamSpec::vector("forward_b", 3, "the optical axis in b").withDefault("[1.0, 0.0, 0.0]"),
        ParamSpec::vector("down_b", 3, "the image's down in b").withDefault("[0.0, 0.0, 1.0]"),
        ParamSpec::real("fov_deg", "horizontal field of view").withDefault("70.0").range(1.0, 170.0).unit("deg"),
        ParamSpec::integer("columns", "rays across").withDefault("40").range(1, 1000),
        ParamSpec::integer("rows", "rays down").withDefault("30").range(1, 1000),
        ParamSpec::integer("keyframes_back", "which keyframe of the window is asked about")
            .withDefault("5")
            .range(0, 1000),
        ParamSpec::real("max_range_m", "the rays' range").withDefault("60.0").greaterThan(0.0).unit("m"),
    };
  }
  std::string exampleParameters() const override { return "{out: /tmp/depth_probe.csv}"; }

  void configure(const YAML::Node& params, const vilog::PluginContext& context) override {
    name_ = context.instance.empty() ? "probe" : context.instance;
    out_path_ = params["out"].as<std::string>();
    const auto vec = [&](const char* key) {
      const auto v = params[key].as<std::vector<double>>();
      return Eigen::Vector3d(v[0], v[1], v[2]);
    };
    origin_b_ = vec("origin_b");
    forward_b_ = vec("forward_b").normalized();
    down_b_ = vec("down_b").normalized();
    fov_rad_ = params["fov_deg"].as<double>() * M_PI / 180.0;
    columns_ = params["columns"].as<int>();
    rows_ = params["rows"].as<int>();
    keyframes_back_ = params["keyframes_back"].as<int>();
    max_range_m_ = params["max_range_m"].as<double>();
  }

  vilog::Modality modality() const override { return 'D'; }
  void initialize(const vilog::SensorContext& context) override {
    context_ = context;
    out_.open(out_path_);
    if (!out_) throw std::runtime_error("test_depth_probe: cannot write " + out_path_);
    out_ << "keyframe,stamp_ns,ox,oy,oz,dx,dy,dz,answered,depth_m,sigma_m,nx,ny,nz,support\n";
    out_.precision(9);
  }
  void consume(const vilog::MeasurementData&) override {}
  vilog::Timestamp readyUntil() const override { return vilog::kTimestampMax; }

  void emit(vilog::WindowBatch&) override {
    const std::vector<vilog::KeyframeInfo> keyframes = context_.graph->keyframes();
    // Keyframes asked about that have left the window: the rays answered then, again.
    for (auto it = answered_rays_.begin(); it != answered_rays_.end();) {
      if (!keyframes.empty() && it->first >= keyframes.front().id) break;
      if (provider_) {
        for (const Eigen::Vector3d& d : it->second) {
          ++asked_after_leaving_;
          answered_after_leaving_ += provider_->depthAlongRay(it->first, origin_b_, d, max_range_m_).has_value();
        }
      }
      it = answered_rays_.erase(it);
    }
    if (static_cast<int>(keyframes.size()) <= keyframes_back_) return;
    const vilog::KeyframeInfo kf = keyframes[keyframes.size() - 1 - static_cast<std::size_t>(keyframes_back_)];
    if (!asked_.insert(kf.id).second) return;
    if (!provider_ && context_.services != nullptr) provider_ = context_.services->get<vilog::DepthProvider>();
    if (!provider_) return;
    const Eigen::Vector3d right_b = down_b_.cross(forward_b_).normalized();
    const double f = (columns_ / 2.0) / std::tan(fov_rad_ / 2.0);
    for (int r = 0; r < rows_; ++r) {
      for (int c = 0; c < columns_; ++c) {
        const double x = (c + 0.5 - columns_ / 2.0) / f, y = (r + 0.5 - rows_ / 2.0) / f;
        const Eigen::Vector3d d = (forward_b_ + x * right_b + y * down_b_).normalized();
        const std::optional<vilog::DepthEstimate> e = provider_->depthAlongRay(kf.id, origin_b_, d, max_range_m_);
        ++rays_;
        answered_ += e.has_value();
        if (e) answered_rays_[kf.id].push_back(d);
        out_ << kf.id << ',' << kf.stamp << ',' << origin_b_.x() << ',' << origin_b_.y() << ',' << origin_b_.z()
             << ',' << d.x() << ',' << d.y() << ',' << d.z() << ',' << (e ? 1 : 0) << ',' << (e ? e->depth_m : 0.0)
             << ',' << (e ? e->sigma_m : 0.0) << ',' << (e ? e->normal_k.x() : 0.0) << ','
             << (e ? e->normal_k.y() : 0.0) << ',' << (e ? e->normal_k.z() : 0.0) << ',' << (e ? e->support : 0)
             << '\n';
      }
    }
    out_.flush();
  }

  std::vector<vilog::ReportValue> report() const override {
    return {{name_ + ".provider_found", {provider_ ? 1.0 : 0.0}},
            {name_ + ".rays", {static_cast<double>(rays_)}},
            {name_ + ".answered", {static_cast<double>(answered_)}},
            {name_ + ".asked_after_leaving", {static_cast<double>(asked_after_leaving_)}},
            {name_ + ".answered_after_leaving", {static_cast<double>(answered_after_leaving_)}}};
  }

 private:
  std::string name_ = "probe";
  std::string out_path_;
  Eigen::Vector3d origin_b_ = Eigen::Vector3d::Zero(), forward_b_ = Eigen::Vector3d::UnitX(),
                  down_b_ = Eigen::Vector3d::UnitZ();
  double fov_rad_ = 1.2, max_range_m_ = 60.0;
  int columns_ = 40, rows_ = 30, keyframes_back_ = 5;
  vilog::SensorContext context_;
  std::shared_ptr<vilog::DepthProvider> provider_;
  std::set<vilog::KeyframeId> asked_;
  std::ofstream out_;
  std::map<vilog::KeyframeId, std::vector<Eigen::Vector3d>> answered_rays_;
  long rays_ = 0, answered_ = 0, asked_after_leaving_ = 0, answered_after_leaving_ = 0;
};

}  // namespace vilog_test

VILOG_REGISTER_PLUGIN(vilog_test::DepthProbe, "test_depth_probe", "1.0.0",
                      "asks the depth_provider service along a camera's rays (a test plugin)")
