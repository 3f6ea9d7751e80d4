#include "camera_generator.h"

#include <algorithm>
#include <cmath>

#include "camera_model.h"

namespace vilog::sim {

CameraGenerator::CameraGenerator(const CameraSetup& setup, const Trajectory& trajectory, const World& world,
                                 const RayCaster& caster, double duration_s, Timestamp start_ns, std::uint64_t seed)
    : setup_(setup),
      trajectory_(trajectory),
      world_(world),
      caster_(caster),
      duration_s_(duration_s),
      start_ns_(start_ns),
      rng_(seed, setup.name) {}

bool CameraGenerator::observe(const Pose& T_w_c, std::uint32_t landmark, Eigen::Vector2d& uv) const {
  const Eigen::Vector3d& p_w = world_.landmarks[landmark].p_w;
  const Eigen::Vector3d p_c = T_w_c.q.conjugate() * (p_w - T_w_c.p);
  const double range = p_c.norm();
  if (p_c.z() < setup_.min_range_m || range > setup_.max_range_m) return false;
  if (!projectRadtan(setup_, p_c, uv)) return false;
  if (uv.x() < 0 || uv.y() < 0 || uv.x() > setup_.width - 1 || uv.y() > setup_.height - 1) return false;
  RayHit hit;
  const Eigen::Vector3d d = (p_w - T_w_c.p) / range;
  if (caster_.cast(T_w_c.p, d, range - 1e-4 * std::max(1.0, range) - 1e-3, hit)) return false;  // occluded
  return true;
}

bool CameraGenerator::next(MeasurementData& out) {
  const Timestamp dt_ns = static_cast<Timestamp>(std::llround(setup_.dt_s * 1e9));
  while (true) {
    const Timestamp stamp = tickStamp(start_ns_, k_, setup_.rate_hz);
    const double t_true = static_cast<double>(stamp + dt_ns - start_ns_) * 1e-9;
    if (t_true > duration_s_ + 1e-9) return false;
    const long long frame = k_++;
    if (t_true < 0.0) continue;
    const bool lost = setup_.loss.contains(t_true);
    const bool dark = setup_.darkness.contains(t_true);
    FeatureFrame ff;
    ff.stamp = stamp;
    ff.width = setup_.width;
    ff.height = setup_.height;
    last_landmarks_.clear();
    if (lost || dark) {
      for (const auto& [lm, tr] : tracks_) cooldown_[lm] = frame + setup_.redetect_cooldown;
      tracks_.clear();
      if (lost) continue;
      out = ff;
      return true;
    }
    const Pose T_w_c = trajectory_.poseAt(t_true) * setup_.T_b_c;
    // Visible landmarks, in id order.
    world_.landmarksNear(T_w_c.p, setup_.max_range_m, candidates_);
    std::sort(candidates_.begin(), candidates_.end());
    std::vector<std::pair<std::uint32_t, Eigen::Vector2d>> visible;
    for (std::uint32_t lm : candidates_) {
      Eigen::Vector2d uv;
      if (observe(T_w_c, lm, uv)) visible.emplace_back(lm, uv);
    }
    // Continue the live tracks.
    std::unordered_map<std::uint32_t, Track> kept;
    std::vector<Eigen::Vector2d> taken;
    std::vector<std::pair<std::uint32_t, Eigen::Vector2d>> fresh;
    const double p_death = 1.0 / std::max(1.0, setup_.mean_track_length);
    for (const auto& [lm, uv] : visible) {
      auto it = tracks_.find(lm);
      if (it == tracks_.end()) {
        auto cd = cooldown_.find(lm);
        if (cd == cooldown_.end() || cd->second <= frame) fresh.emplace_back(lm, uv);
        continue;
      }
      if (rng_.bernoulli(p_death)) {
        cooldown_[lm] = frame + setup_.redetect_cooldown;
        continue;
      }
      kept.emplace(lm, it->second);
      taken.push_back(uv);
    }
    for (const auto& [lm, tr] : tracks_) {
      if (!kept.count(lm) && !cooldown_.count(lm)) cooldown_[lm] = frame + setup_.redetect_cooldown;
    }
    // New detections in random order, spread out like a corner detector's with a minimum distance.
    for (size_t i = fresh.size(); i > 1; --i) std::swap(fresh[i - 1], fresh[rng_.below(i)]);
    const double min_d2 = setup_.min_distance_px * setup_.min_distance_px;
    for (const auto& [lm, uv] : fresh) {
      if (static_cast<int>(kept.size()) >= setup_.max_features) break;
      bool crowded = false;
      for (const auto& q : taken) {
        if ((q - uv).squaredNorm() < min_d2) {
          crowded = true;
          break;
        }
      }
      if (crowded) continue;
      kept.emplace(lm, Track{next_track_id_++});
      taken.push_back(uv);
      cooldown_.erase(lm);
    }
    tracks_.swap(kept);
    // Emit in track-id order.
    std::vector<std::pair<std::uint64_t, std::uint32_t>> order;
    order.reserve(tracks_.size());
    for (const auto& [lm, tr] : tracks_) order.emplace_back(tr.id, lm);
    std::sort(order.begin(), order.end());
    const double h = 1e-3;
    const Pose T_w_c_a = trajectory_.poseAt(t_true - h) * setup_.T_b_c;
    const Pose T_w_c_b = trajectory_.poseAt(t_true + h) * setup_.T_b_c;
    for (const auto& [id, lm] : order) {
      Feature f;
      f.id = id;
      const Eigen::Vector3d& p_w = world_.landmarks[lm].p_w;
      projectRadtan(setup_, T_w_c.q.conjugate() * (p_w - T_w_c.p), f.uv);
      Eigen::Vector2d ua = f.uv, ub = f.uv;
      projectRadtan(setup_, T_w_c_a.q.conjugate() * (p_w - T_w_c_a.p), ua);
      projectRadtan(setup_, T_w_c_b.q.conjugate() * (p_w - T_w_c_b.p), ub);
      f.velocity_px = (ub - ua) / (2 * h);
      const double nu = rng_.normal(), nv = rng_.normal();
      if (setup_.noise) f.uv += setup_.pixel_noise_px * Eigen::Vector2d(nu, nv);
      ff.features.push_back(f);
      last_landmarks_.push_back(lm);
    }
    // Forget cooldowns that have expired, so the map stays small.
    for (auto it = cooldown_.begin(); it != cooldown_.end();) {
      it = it->second <= frame ? cooldown_.erase(it) : std::next(it);
    }
    out = ff;
    return true;
  }
}

}  // namespace vilog::sim
