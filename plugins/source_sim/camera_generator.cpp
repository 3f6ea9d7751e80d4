#include "camera_generator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "camera_model.h"

namespace vilog::sim {

CameraGenerator::CameraGenerator(const CameraSetup& setup, const Trajectory& trajectory, const World& world,
                                 const RayCaster& caster, double duration_s, Timestamp start_ns, std::uint64_t seed,
                                 const CameraFaults& faults)
    : setup_(setup),
      trajectory_(trajectory),
      world_(world),
      caster_(caster),
      duration_s_(duration_s),
      start_ns_(start_ns),
      rng_(seed, setup.name),
      faults_setup_(faults),
      jitter_seed_(streamSeed(seed, setup.name + "/trigger_jitter")),
      track_seed_(streamSeed(seed, setup.name + "/wrong_tracks")),
      frame_seed_(streamSeed(seed, setup.name + "/wrong_frames")),
      velocity_seed_(streamSeed(seed, setup.name + "/velocity_noise")) {
  if (!setup_.noise) {  // noise: false turns every random kind off (the dt steps stay)
    faults_setup_.track_jump_rate = faults_setup_.track_switch_rate = 0.0;
    faults_setup_.wrong_frame_rate = 0.0;
    faults_setup_.trigger_jitter_s = 0.0;
    faults_setup_.velocity_noise_px_s = 0.0;
  }
  std::ostringstream note;
  note << "keyframe_grid: " << faults_setup_.keyframe_grid
       << " (track_jump, track_switch and wrong_frame start on frames k = 0 mod keyframe_grid, k = round((stamp_ns - "
       << start_ns_ << ") * rate_hz / 1e9), rate_hz " << setup_.rate_hz << ")";
  faults_.notes.push_back(note.str());
}

bool CameraGenerator::inImage(const Pose& T_w_c, std::uint32_t landmark, Eigen::Vector2d& uv) const {
  const Eigen::Vector3d p_c = T_w_c.q.conjugate() * (world_.landmarks[landmark].p_w - T_w_c.p);
  if (p_c.z() < setup_.min_range_m || p_c.norm() > setup_.max_range_m) return false;
  if (!projectRadtan(setup_, p_c, uv)) return false;
  return uv.x() >= 0 && uv.y() >= 0 && uv.x() <= setup_.width - 1 && uv.y() <= setup_.height - 1;
}

bool CameraGenerator::observe(const Pose& T_w_c, std::uint32_t landmark, Eigen::Vector2d& uv) const {
  if (!inImage(T_w_c, landmark, uv)) return false;
  const Eigen::Vector3d& p_w = world_.landmarks[landmark].p_w;
  const double range = (p_w - T_w_c.p).norm();
  RayHit hit;
  const Eigen::Vector3d d = (p_w - T_w_c.p) / range;
  if (caster_.cast(T_w_c.p, d, range - 1e-4 * std::max(1.0, range) - 1e-3, hit)) return false;  // occluded
  return true;
}

std::int64_t CameraGenerator::pickWrong(const Eigen::Vector2d& uv, std::uint32_t self, double max_px,
                                        std::uint64_t seed, std::uint64_t a, std::uint64_t b) const {
  const double lo2 = faults_setup_.jump_min_px * faults_setup_.jump_min_px;
  const double hi2 = max_px * max_px;
  std::vector<std::uint32_t> near, far;
  for (const auto& [lm, q] : visible_) {
    if (lm == self) continue;
    const double d2 = (q - uv).squaredNorm();
    if (d2 < lo2) continue;
    (d2 <= hi2 ? near : far).push_back(lm);
  }
  const auto& pool = near.empty() ? far : near;
  if (pool.empty()) return -1;
  const auto i = static_cast<size_t>(hashUniform(seed, a, b, 7) * static_cast<double>(pool.size()));
  return pool[std::min(i, pool.size() - 1)];
}

bool CameraGenerator::next(MeasurementData& out) {
  const Timestamp dt_ns = static_cast<Timestamp>(std::llround(setup_.dt_s * 1e9));
  const CameraFaults& fs = faults_setup_;
  while (true) {
    const Timestamp stamp = tickStamp(start_ns_, k_, setup_.rate_hz);
    // The frame's schedule (end, loss, darkness) follows the truth's dt; what it shows follows
    // the offset in force (a dt step) plus the trigger jitter.
    const double t_sched = static_cast<double>(stamp + dt_ns - start_ns_) * 1e-9;
    if (t_sched > duration_s_ + 1e-9) return false;
    const long long frame = k_++;
    if (t_sched < 0.0) continue;
    Timestamp offset_ns = dt_ns;
    for (const auto& [t_step, dt_step] : fs.dt_steps) {
      if (t_sched >= t_step) offset_ns = static_cast<Timestamp>(std::llround(dt_step * 1e9));
    }
    double t_true = static_cast<double>(stamp + offset_ns - start_ns_) * 1e-9;
    double jitter = 0.0;
    if (fs.trigger_jitter_s > 0.0) {
      jitter = fs.trigger_jitter_s * hashNormal(jitter_seed_, static_cast<std::uint64_t>(frame));
      t_true += jitter;
    }
    const bool lost = setup_.loss.contains(t_sched);
    const bool dark = setup_.darkness.contains(t_sched);
    FeatureFrame ff;
    ff.stamp = stamp;
    ff.width = setup_.width;
    ff.height = setup_.height;
    last_landmarks_.clear();
    if (lost) faults_.add(stamp, "loss");
    if (!lost && fs.offsetVaries()) faults_.add(stamp, "time_offset", {}, static_cast<double>(offset_ns) * 1e-9 + jitter);
    if (lost || dark) {
      for (const auto& [lm, tr] : tracks_) cooldown_[lm] = frame + setup_.redetect_cooldown;
      tracks_.clear();
      if (lost) continue;
      faults_.add(stamp, "darkness");
      out = ff;
      return true;
    }
    const Pose T_w_c = trajectory_.poseAt(t_true) * setup_.T_b_c;
    // Visible landmarks, in id order.
    world_.landmarksNear(T_w_c.p, setup_.max_range_m, candidates_);
    std::sort(candidates_.begin(), candidates_.end());
    visible_.clear();
    for (std::uint32_t lm : candidates_) {
      Eigen::Vector2d uv;
      if (observe(T_w_c, lm, uv)) visible_.emplace_back(lm, uv);
    }
    // Continue the live tracks.
    std::unordered_map<std::uint32_t, Track> kept;
    std::vector<Eigen::Vector2d> taken;
    std::vector<std::pair<std::uint32_t, Eigen::Vector2d>> fresh;
    const double p_death = 1.0 / std::max(1.0, setup_.mean_track_length);
    for (const auto& [lm, uv] : visible_) {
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
      kept.emplace(lm, Track{next_track_id_, -1, false});
      faults_.tracks.push_back(TrackBirth{next_track_id_, lm});
      ++next_track_id_;
      taken.push_back(uv);
      cooldown_.erase(lm);
    }
    tracks_.swap(kept);
    // Emit in track-id order.
    std::vector<std::pair<std::uint64_t, std::uint32_t>> order;
    order.reserve(tracks_.size());
    for (const auto& [lm, tr] : tracks_) order.emplace_back(tr.id, lm);
    std::sort(order.begin(), order.end());
    // A wrong frame: which of its live tracks are wrong (a partial shuffle by the frame's draws,
    // so that the choice depends on no other fault kind).
    const bool grid_frame = frame % fs.keyframe_grid == 0;
    const auto uframe = static_cast<std::uint64_t>(frame);
    std::vector<char> wrong_in_frame(order.size(), 0);
    if (grid_frame && fs.wrong_frame_rate > 0.0 && !order.empty() &&
        hashUniform(frame_seed_, uframe) < fs.wrong_frame_rate) {
      std::vector<size_t> idx(order.size());
      for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
      const auto n_wrong = static_cast<size_t>(std::ceil(fs.wrong_frame_share * static_cast<double>(idx.size()) - 1e-9));
      for (size_t i = 0; i < n_wrong; ++i) {
        const size_t j = i + std::min(idx.size() - i - 1,
                                      static_cast<size_t>(hashUniform(frame_seed_, uframe, 1, i) *
                                                          static_cast<double>(idx.size() - i)));
        std::swap(idx[i], idx[j]);
        wrong_in_frame[idx[i]] = 1;
      }
    }
    std::vector<std::uint64_t> wrong_ids;
    const double h = 1e-3;
    const Pose T_w_c_a = trajectory_.poseAt(t_true - h) * setup_.T_b_c;
    const Pose T_w_c_b = trajectory_.poseAt(t_true + h) * setup_.T_b_c;
    for (size_t i = 0; i < order.size(); ++i) {
      const auto [id, lm] = order[i];
      Track& tr = tracks_[lm];
      // Always draw, so that the main stream does not depend on any fault.
      const double nu = rng_.normal(), nv = rng_.normal();
      std::int64_t shown = lm;
      Eigen::Vector2d uv_true;
      projectRadtan(setup_, T_w_c.q.conjugate() * (world_.landmarks[lm].p_w - T_w_c.p), uv_true);
      if (tr.switched_to >= 0) {
        // Dropped once the wrong landmark leaves the image (a tracker would lose it there).
        Eigen::Vector2d uv_b;
        if (!tr.dropped && !inImage(T_w_c, static_cast<std::uint32_t>(tr.switched_to), uv_b)) tr.dropped = true;
        faults_.add(stamp, "track_switch", {id}, tr.dropped ? -1.0 : static_cast<double>(tr.switched_to));
        if (!tr.dropped) shown = tr.switched_to;
      } else if (grid_frame && fs.trackFaults()) {
        const double u = hashUniform(track_seed_, uframe, id);
        if (u < fs.track_jump_rate + fs.track_switch_rate) {
          const std::int64_t b = pickWrong(uv_true, lm, fs.jump_max_px, track_seed_, uframe, id);
          if (b >= 0) {
            shown = b;
            const bool jump = u < fs.track_jump_rate;
            if (!jump) tr.switched_to = b;
            faults_.add(stamp, jump ? "track_jump" : "track_switch", {id}, static_cast<double>(b));
          }
        }
      }
      if (wrong_in_frame[i]) {
        const std::int64_t b =
            pickWrong(uv_true, lm, std::numeric_limits<double>::infinity(), frame_seed_, uframe, id);
        if (b >= 0) {
          shown = b;
          wrong_ids.push_back(id);
        }
      }
      if (tr.dropped) continue;
      Feature f;
      f.id = id;
      const Eigen::Vector3d& p_w = world_.landmarks[static_cast<size_t>(shown)].p_w;
      projectRadtan(setup_, T_w_c.q.conjugate() * (p_w - T_w_c.p), f.uv);
      Eigen::Vector2d ua = f.uv, ub = f.uv;
      projectRadtan(setup_, T_w_c_a.q.conjugate() * (p_w - T_w_c_a.p), ua);
      projectRadtan(setup_, T_w_c_b.q.conjugate() * (p_w - T_w_c_b.p), ub);
      f.velocity_px = (ub - ua) / (2 * h);
      if (fs.velocity_noise_px_s > 0.0) {
        f.velocity_px += fs.velocity_noise_px_s *
                         Eigen::Vector2d(hashNormal(velocity_seed_, uframe, id, 0), hashNormal(velocity_seed_, uframe, id, 1));
      }
      if (setup_.noise) f.uv += setup_.pixel_noise_px * Eigen::Vector2d(nu, nv);
      ff.features.push_back(f);
      last_landmarks_.push_back(lm);
    }
    if (!wrong_ids.empty()) {
      const double share = static_cast<double>(wrong_ids.size()) / static_cast<double>(order.size());
      faults_.add(stamp, "wrong_frame", std::move(wrong_ids), share);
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
