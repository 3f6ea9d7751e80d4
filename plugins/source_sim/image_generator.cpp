#include "image_generator.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "camera_model.h"
#include "random_stream.h"
#include "vilog/errors.h"

namespace vilog::sim {
namespace {

std::string shortest(double v) {
  if (!std::isfinite(v)) return "nan";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

}  // namespace

ImageGenerator::ImageGenerator(const CameraSetup& setup, const Trajectory& trajectory, const World& world,
                               const RayCaster& caster, std::shared_ptr<const LandmarkPatches> patches,
                               double duration_s, Timestamp start_ns, Timestamp begin_ns, std::uint64_t seed,
                               const CameraFaults& faults, bool render)
    : setup_(setup),
      trajectory_(trajectory),
      world_(world),
      caster_(caster),
      patches_(std::move(patches)),
      duration_s_(duration_s),
      start_ns_(start_ns),
      begin_ns_(begin_ns),
      jitter_seed_(streamSeed(seed, setup.name + "/trigger_jitter")),
      noise_seed_(streamSeed(seed, setup.name + "/exposure_noise")),
      faults_setup_(faults) {
  if (!setup_.noise) {
    faults_setup_.trigger_jitter_s = 0.0;
    setup_.exposure_noise = setup_.dark_noise = 0.0;
  }
  if (render) renderer_ = std::make_unique<ImageRenderer>(setup_, world_, caster_, *patches_);
}

double ImageGenerator::sceneTime(long long k, double& t_sched) const {
  const Timestamp dt_ns = static_cast<Timestamp>(std::llround(setup_.dt_s * 1e9));
  const Timestamp stamp = tickStamp(start_ns_, k, setup_.rate_hz);
  t_sched = static_cast<double>(stamp + dt_ns - start_ns_) * 1e-9;
  Timestamp offset_ns = dt_ns;
  for (const auto& [t_step, dt_step] : faults_setup_.dt_steps) {
    if (t_sched >= t_step) offset_ns = static_cast<Timestamp>(std::llround(dt_step * 1e9));
  }
  double t_true = static_cast<double>(stamp + offset_ns - start_ns_) * 1e-9;
  if (faults_setup_.trigger_jitter_s > 0.0) {
    t_true += faults_setup_.trigger_jitter_s * hashNormal(jitter_seed_, static_cast<std::uint64_t>(k));
  }
  return t_true;
}

void ImageGenerator::computeTruth(double t_true, double t_next) {
  truth_.clear();
  const Pose T_w_c = trajectory_.poseAt(t_true) * setup_.T_b_c;
  const Pose T_c_w = T_w_c.inverse();
  const Pose T_c_w_next = (trajectory_.poseAt(t_next) * setup_.T_b_c).inverse();
  const double h = 1e-3;
  const Pose T_c_w_a = (trajectory_.poseAt(t_true - h) * setup_.T_b_c).inverse();
  const Pose T_c_w_b = (trajectory_.poseAt(t_true + h) * setup_.T_b_c).inverse();
  world_.landmarksNear(T_w_c.p, setup_.max_range_m, candidates_);
  std::sort(candidates_.begin(), candidates_.end());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::uint32_t lm : candidates_) {
    const Eigen::Vector3d& p_w = world_.landmarks[lm].p_w;
    const Eigen::Vector3d p_c = T_c_w * p_w;
    Eigen::Vector2d uv;
    if (p_c.z() < setup_.min_range_m || p_c.norm() > setup_.max_range_m) continue;
    if (!projectRadtan(setup_, p_c, uv)) continue;
    if (uv.x() < 0 || uv.y() < 0 || uv.x() > setup_.width - 1 || uv.y() > setup_.height - 1) continue;
    const double range = (p_w - T_w_c.p).norm();
    RayHit hit;
    if (caster_.cast(T_w_c.p, (p_w - T_w_c.p) / range, range - 1e-4 * std::max(1.0, range) - 1e-3, hit)) continue;
    LandmarkView view;
    view.landmark = lm;
    view.uv = uv;
    view.depth_m = p_c.z();
    Eigen::Vector2d uv_next, ua, ub;
    view.flow_px = projectRadtan(setup_, T_c_w_next * p_w, uv_next) ? Eigen::Vector2d(uv_next - uv) : Eigen::Vector2d(nan, nan);
    if (projectRadtan(setup_, T_c_w_a * p_w, ua) && projectRadtan(setup_, T_c_w_b * p_w, ub)) {
      view.velocity_px_s = (ub - ua) / (2 * h);
    } else {
      view.velocity_px_s = Eigen::Vector2d(nan, nan);
    }
    truth_.push_back(view);
  }
}

bool ImageGenerator::next(MeasurementData& out) {
  while (true) {
    const long long frame = k_++;
    const Timestamp stamp = tickStamp(start_ns_, frame, setup_.rate_hz);
    double t_sched;
    const double t_true = sceneTime(frame, t_sched);
    if (t_sched > duration_s_ + 1e-9) return false;
    if (t_sched < 0.0 || stamp < begin_ns_) continue;
    if (setup_.loss.contains(t_sched)) {
      faults_.add(stamp, "loss");
      continue;
    }
    if (faults_setup_.offsetVaries()) {
      faults_.add(stamp, "time_offset", {}, t_true - static_cast<double>(stamp - start_ns_) * 1e-9);
    }
    const bool dark = setup_.darkness.contains(t_sched);
    if (dark) faults_.add(stamp, "darkness");
    last_t_true_ = t_true;
    if (keep_truth_) {
      double t_sched_next;
      computeTruth(t_true, sceneTime(frame + 1, t_sched_next));
    }
    if (renderer_) {
      const Pose T_w_c = trajectory_.poseAt(t_true) * setup_.T_b_c;
      out = renderer_->render(T_w_c, stamp, dark ? setup_.dark_gain : 1.0, dark ? setup_.dark_noise : setup_.exposure_noise,
                              noise_seed_, static_cast<std::uint64_t>(frame));
    } else {
      Image image;
      image.stamp = stamp;
      image.width = setup_.width;
      image.height = setup_.height;
      image.step = setup_.width;
      out = image;
    }
    return true;
  }
}

void writeImageTruth(const std::string& directory, const std::string& camera, ImageGenerator& generator) {
  const auto path = std::filesystem::path(directory) / (camera + "_image_truth.csv");
  std::ofstream csv(path);
  if (!csv) throw InputError(path.string() + ": cannot open for writing");
  csv << "# landmarks each rendered frame of " << camera
      << " shows (docs/dataset_format.md): depth = z in the camera frame; flow = projection in the next frame "
         "minus this one (px); velocity = d(u, v)/dt (px/s)\n";
  csv << "stamp_ns,landmark,u_px,v_px,depth_m,flow_u_px,flow_v_px,velocity_u_px_s,velocity_v_px_s\n";
  generator.setKeepTruth(true);
  MeasurementData m;
  while (generator.next(m)) {
    const Timestamp stamp = stampOf(m);
    for (const LandmarkView& v : generator.lastTruth()) {
      csv << stamp << ',' << v.landmark << ',' << shortest(v.uv.x()) << ',' << shortest(v.uv.y()) << ','
          << shortest(v.depth_m) << ',' << shortest(v.flow_px.x()) << ',' << shortest(v.flow_px.y()) << ','
          << shortest(v.velocity_px_s.x()) << ',' << shortest(v.velocity_px_s.y()) << '\n';
    }
  }
  if (!csv) throw InputError(path.string() + ": write failed");
}

}  // namespace vilog::sim
