// The simulator's faults (issue #10): every kind at its configured rate, counted against the
// list written beside the data, and nowhere else; each kind's own random stream, so that
// turning one off leaves the other kinds' entries and every other byte alone.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "camera_model.h"
#include "sim_source.h"
#include "stream_bytes.h"
#include "vilog/dataset/folder_reader.h"
#include "vilog/dataset/folder_writer.h"
#include "vilog/errors.h"

namespace vilog::sim {
namespace {

namespace fs = std::filesystem;

constexpr Timestamp kStart = 1700000000LL * 1000000000LL;

struct Row {
  Timestamp stamp = 0;
  std::string kind;
  std::vector<std::uint64_t> ids;
  std::string value;
  double number() const { return std::stod(value); }
};

// A run of the sim source: its measurements and what writeExtras() wrote beside them.
struct SimRun {
  std::unique_ptr<SimSource> source;
  std::vector<Measurement> data;
  std::map<std::string, std::vector<Row>> faults;         // sensor → rows
  std::map<std::uint64_t, std::uint32_t> track_landmark;  // camera tracks
  fs::path dir;
};

std::vector<Row> readFaults(const fs::path& file) {
  std::ifstream in(file);
  EXPECT_TRUE(in.good()) << file;
  std::vector<Row> rows;
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      EXPECT_EQ(line, "stamp_ns,kind,ids,value");
      header = true;
      continue;
    }
    std::stringstream ss(line);
    std::string stamp, kind, ids, value;
    std::getline(ss, stamp, ',');
    std::getline(ss, kind, ',');
    std::getline(ss, ids, ',');
    std::getline(ss, value);
    Row r;
    r.stamp = std::stoll(stamp);
    r.kind = kind;
    std::stringstream is(ids);
    std::uint64_t id;
    while (is >> id) r.ids.push_back(id);
    r.value = value;
    rows.push_back(r);
  }
  return rows;
}

SimRun simulate(const std::string& params, const std::vector<std::pair<std::string, std::string>>& sensors,
                const std::string& tag) {
  SimRun r;
  r.source = std::make_unique<SimSource>();
  r.source->configure(YAML::Load(params), PluginContext{"source", "source", "", nullptr});
  SourceContext context;
  for (const auto& [name, plugin] : sensors) context.sensors.push_back(SensorRequest{name, plugin, "", YAML::Node()});
  r.source->open(context);
  Measurement m;
  while (r.source->next(m)) r.data.push_back(m);
  r.dir = fs::temp_directory_path() / ("vilog_sim_faults_" + tag);
  fs::remove_all(r.dir);
  r.source->writeExtras(r.dir.string());
  for (const auto& [name, plugin] : sensors) {
    r.faults[name] = readFaults(r.dir / (name + "_faults.csv"));
    if (plugin != "camera") continue;
    std::ifstream in(r.dir / (name + "_tracks.csv"));
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#' || line[0] == 't') continue;
      std::uint64_t id = 0;
      unsigned lm = 0;
      EXPECT_EQ(std::sscanf(line.c_str(), "%lu,%u", &id, &lm), 2) << line;
      r.track_landmark[id] = lm;
    }
  }
  return r;
}

long long frameIndex(Timestamp stamp, double rate_hz) {
  return std::llround(static_cast<double>(stamp - kStart) * 1e-9 * rate_hz);
}

std::vector<const FeatureFrame*> frames(const SimRun& r) {
  std::vector<const FeatureFrame*> out;
  for (const auto& m : r.data) {
    if (const auto* f = std::get_if<FeatureFrame>(&m.data)) out.push_back(f);
  }
  return out;
}

// The camera faults at raised rates, with the default trigger jitter and velocity noise, a
// time-offset step, and pixel noise: every feature reprojects (within 5 σ of the pixel noise)
// onto the landmark the lists say it shows, at the stamp plus the listed offset; a wrong one is
// at least jump_min_px from its own landmark; the onsets are on the keyframe grid; the rates
// are the configured ones.
TEST(SimCameraFaults, EveryKindAtItsRateOnGridFramesAndNowhereElse) {
  const SimRun r = simulate(
      "{scenario: urban, duration_s: 240, seed: 3, truth: {cam0: {dt_s: 0.015}},"
      " faults: {camera: {track_jump_rate: 0.02, track_switch_rate: 0.01, wrong_frame_rate: 0.2,"
      " dt_steps: [[120.0, 0.03]]}}}",
      {{"cam0", "camera"}}, "rates");
  const CameraSetup setup;
  const auto& world = r.source->scenario().world;
  const auto& traj = r.source->scenario().trajectory;
  // What the lists say about each (stamp, feature).
  std::map<Timestamp, double> offset;
  std::map<std::pair<Timestamp, std::uint64_t>, std::int64_t> shown;  // −1: dropped
  std::map<Timestamp, std::vector<std::uint64_t>> wrong_frames;
  std::set<std::uint64_t> switched;
  std::set<std::pair<Timestamp, std::uint64_t>> ongoing_switch;
  size_t jumps = 0, switches = 0;
  for (const Row& row : r.faults.at("cam0")) {
    if (row.kind == "time_offset") {
      offset[row.stamp] = row.number();
      continue;
    }
    if (row.kind == "wrong_frame") {
      EXPECT_EQ(frameIndex(row.stamp, setup.rate_hz) % 5, 0) << row.stamp;
      EXPECT_GE(row.number(), 0.6);
      wrong_frames[row.stamp] = row.ids;
      continue;
    }
    ASSERT_TRUE(row.kind == "track_jump" || row.kind == "track_switch") << row.kind;
    ASSERT_EQ(row.ids.size(), 1u);
    const bool onset = row.kind == "track_jump" || switched.insert(row.ids[0]).second;
    if (onset) {
      EXPECT_EQ(frameIndex(row.stamp, setup.rate_hz) % 5, 0) << row.kind << " " << row.stamp;
      (row.kind == "track_jump" ? jumps : switches)++;
    } else {
      ongoing_switch.insert({row.stamp, row.ids[0]});
    }
    shown[{row.stamp, row.ids[0]}] = static_cast<std::int64_t>(row.number());
  }
  EXPECT_TRUE(std::all_of(shown.begin(), shown.end(), [](const auto& s) { return s.second >= -1; }));
  size_t eligible = 0, grid_frames = 0, listed_wrong = 0, features = 0, dropped_seen = 0;
  double worst = 0.0;
  std::vector<double> offsets_before, offsets_after;
  for (const FeatureFrame* f : frames(r)) {
    ASSERT_TRUE(offset.count(f->stamp)) << "every frame's offset is listed when it varies";
    const double dt = offset.at(f->stamp);
    (toSeconds(f->stamp - kStart) < 120.0 - 0.015 ? offsets_before : offsets_after).push_back(dt);
    const Pose T_w_c = traj.poseAt(toSeconds(f->stamp - kStart) + dt) * setup.T_b_c;
    const bool grid = frameIndex(f->stamp, setup.rate_hz) % 5 == 0;
    const auto wf = wrong_frames.find(f->stamp);
    const std::set<std::uint64_t> wrong_here = wf == wrong_frames.end()
                                                   ? std::set<std::uint64_t>{}
                                                   : std::set<std::uint64_t>(wf->second.begin(), wf->second.end());
    if (wf != wrong_frames.end()) {  // the share of the live tracks: a dropped one is absent from the frame
      size_t dropped_here = 0;
      for (auto it = shown.lower_bound({f->stamp, 0}); it != shown.end() && it->first.first == f->stamp; ++it) {
        dropped_here += it->second == -1;
      }
      const size_t live = f->features.size() + dropped_here;
      EXPECT_EQ(wf->second.size(), static_cast<size_t>(std::ceil(0.7 * live - 1e-9)));
    }
    if (grid && !f->features.empty()) ++grid_frames;
    for (const Feature& feat : f->features) {
      ++features;
      const std::uint32_t own = r.track_landmark.at(feat.id);
      const auto s = shown.find({f->stamp, feat.id});
      ASSERT_TRUE(s == shown.end() || s->second >= 0) << "a dropped feature is not in the frame";
      if (grid && !ongoing_switch.count({f->stamp, feat.id})) ++eligible;
      std::int64_t lm = s == shown.end() ? own : s->second;
      if (wrong_here.count(feat.id)) {
        lm = -2;  // a wrong frame's feature: any landmark >= jump_min_px away; found below
      }
      Eigen::Vector2d uv_own;
      ASSERT_TRUE(projectRadtan(setup, T_w_c.inverse() * world.landmarks[own].p_w, uv_own));
      if (lm == -2) {
        ++listed_wrong;
        EXPECT_GT((feat.uv - uv_own).norm(), 5.0 - 5 * 0.7) << "a wrong frame's feature is off its landmark";
        continue;
      }
      Eigen::Vector2d uv;
      ASSERT_TRUE(projectRadtan(setup, T_w_c.inverse() * world.landmarks[lm].p_w, uv));
      worst = std::max(worst, (uv - feat.uv).norm());
      if (lm != own) {
        ++listed_wrong;
        EXPECT_GE((uv - uv_own).norm(), 5.0) << "a wrong track jumps at least jump_min_px";
      }
    }
  }
  for (const auto& [key, lm] : shown) dropped_seen += lm == -1;
  EXPECT_LT(worst, 6 * 0.7) << "every feature shows the landmark its lists say, at the listed offset";
  // The rates, against the eligible observations (grid frames, tracks not already switched).
  const auto near = [](double measured, double expected, double tolerance) {
    return std::fabs(measured / expected - 1.0) < tolerance;
  };
  EXPECT_GT(eligible, 20000u);
  EXPECT_TRUE(near(static_cast<double>(jumps) / eligible, 0.02, 0.15)) << jumps << " / " << eligible;
  EXPECT_TRUE(near(static_cast<double>(switches) / eligible, 0.01, 0.2)) << switches << " / " << eligible;
  EXPECT_TRUE(near(static_cast<double>(wrong_frames.size()) / grid_frames, 0.2, 0.3))
      << wrong_frames.size() << " / " << grid_frames;
  EXPECT_GT(listed_wrong, 0u);
  EXPECT_LT(listed_wrong, features / 5);
  // The offsets: the truth's, then the step's, each with the default 0.5 ms trigger jitter.
  for (const auto* v : {&offsets_before, &offsets_after}) {
    const double expected = v == &offsets_before ? 0.015 : 0.03;
    double mean = 0, var = 0;
    for (double x : *v) mean += x / v->size();
    for (double x : *v) var += (x - mean) * (x - mean) / v->size();
    EXPECT_NEAR(mean, expected, 1e-4);
    EXPECT_NEAR(std::sqrt(var), 0.0005, 0.00005);
  }
  std::printf("jumps %zu switches %zu of %zu eligible; wrong frames %zu of %zu; dropped %zu\n", jumps, switches,
              eligible, wrong_frames.size(), grid_frames, dropped_seen);
}

// (stamp, feature id) → the feature's bytes (pixel, velocity).
std::map<std::pair<Timestamp, std::uint64_t>, std::string> featureBytes(const SimRun& r, bool velocity = true) {
  std::map<std::pair<Timestamp, std::uint64_t>, std::string> out;
  for (const FeatureFrame* f : frames(r)) {
    for (const Feature& feat : f->features) {
      std::string b(reinterpret_cast<const char*>(feat.uv.data()), 2 * sizeof(double));
      if (velocity) b.append(reinterpret_cast<const char*>(feat.velocity_px.data()), 2 * sizeof(double));
      out[{f->stamp, feat.id}] = b;
    }
  }
  return out;
}

std::vector<Row> ofKinds(const std::vector<Row>& rows, const std::set<std::string>& kinds) {
  std::vector<Row> out;
  for (const Row& r : rows) {
    if (kinds.count(r.kind)) out.push_back(r);
  }
  return out;
}

bool sameRows(const std::vector<Row>& a, const std::vector<Row>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].stamp != b[i].stamp || a[i].kind != b[i].kind || a[i].ids != b[i].ids || a[i].value != b[i].value) {
      return false;
    }
  }
  return true;
}

TEST(SimCameraFaults, EachKindOffLeavesTheOtherBytesAlone) {
  const std::string base =
      "{scenario: urban, duration_s: 120, seed: 5, faults: {camera: {trigger_jitter_s: 0, velocity_noise_px_s: 0,";
  const std::string off = " track_jump_rate: 0, track_switch_rate: 0, wrong_frame_rate: 0}}}";
  const SimRun clean = simulate(base + off, {{"cam0", "camera"}}, "clean");
  const SimRun tracks = simulate(base + " track_jump_rate: 0.02, track_switch_rate: 0.01, wrong_frame_rate: 0}}}",
                                 {{"cam0", "camera"}}, "tracks");
  const SimRun wrong = simulate(base + " track_jump_rate: 0, track_switch_rate: 0, wrong_frame_rate: 0.2}}}",
                                {{"cam0", "camera"}}, "wrong");
  const SimRun both = simulate(base + " track_jump_rate: 0.02, track_switch_rate: 0.01, wrong_frame_rate: 0.2}}}",
                               {{"cam0", "camera"}}, "both");
  EXPECT_TRUE(clean.faults.at("cam0").empty()) << "no kind on, nothing listed";
  EXPECT_EQ(clean.track_landmark, both.track_landmark) << "faults change no track's life";
  // Each kind's own list does not depend on the other kind.
  const std::set<std::string> track_kinds{"track_jump", "track_switch"}, frame_kinds{"wrong_frame"};
  const auto track_rows = ofKinds(tracks.faults.at("cam0"), track_kinds);
  const auto frame_rows = ofKinds(wrong.faults.at("cam0"), frame_kinds);
  EXPECT_GT(track_rows.size(), 100u);
  EXPECT_GT(frame_rows.size(), 10u);
  EXPECT_TRUE(sameRows(track_rows, ofKinds(both.faults.at("cam0"), track_kinds)));
  EXPECT_TRUE(sameRows(frame_rows, ofKinds(both.faults.at("cam0"), frame_kinds)));
  // The data differ from the clean run exactly at the listed entries.
  const auto reference = featureBytes(clean);
  for (const SimRun* x : {&tracks, &wrong, &both}) {
    std::set<std::pair<Timestamp, std::uint64_t>> listed, dropped;
    for (const Row& row : x->faults.at("cam0")) {
      for (std::uint64_t id : row.ids) {
        listed.insert({row.stamp, id});
        if (row.kind == "track_switch" && row.value == "-1") dropped.insert({row.stamp, id});
      }
    }
    const auto bytes = featureBytes(*x);
    size_t differing = 0;
    for (const auto& [key, b] : reference) {
      const auto it = bytes.find(key);
      if (it == bytes.end()) {
        EXPECT_TRUE(dropped.count(key)) << "a feature is missing but not listed as dropped";
        continue;
      }
      if (it->second != b) {
        ++differing;
        EXPECT_TRUE(listed.count(key)) << "a feature differs but is not listed: " << key.first << " " << key.second;
      } else {
        EXPECT_FALSE(listed.count(key) && !dropped.count(key)) << "a listed feature is unchanged";
      }
    }
    for (const auto& [key, b] : bytes) EXPECT_TRUE(reference.count(key)) << "no feature appears from nowhere";
    EXPECT_GT(differing, 100u);
    EXPECT_EQ(frames(*x).size(), frames(clean).size());
  }
  // Velocity noise: the pixels stay, every velocity changes by the configured σ.
  const SimRun noisy = simulate(base + off + "", {{"cam0", "camera"}}, "velocity_off");  // same as clean
  EXPECT_EQ(featureBytes(noisy), reference);
  const SimRun velocity = simulate(
      "{scenario: urban, duration_s: 120, seed: 5, faults: {camera: {trigger_jitter_s: 0,"
      " velocity_noise_px_s: 4, track_jump_rate: 0, track_switch_rate: 0}}}",
      {{"cam0", "camera"}}, "velocity");
  EXPECT_EQ(featureBytes(velocity, false), featureBytes(clean, false));
  double sum2 = 0;
  size_t n = 0;
  const auto fa = frames(clean), fb = frames(velocity);
  ASSERT_EQ(fa.size(), fb.size());
  for (size_t i = 0; i < fa.size(); ++i) {
    ASSERT_EQ(fa[i]->features.size(), fb[i]->features.size());
    for (size_t j = 0; j < fa[i]->features.size(); ++j) {
      const Eigen::Vector2d d = fb[i]->features[j].velocity_px - fa[i]->features[j].velocity_px;
      sum2 += d.squaredNorm();
      n += 2;
    }
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 4.0, 0.1);
  EXPECT_TRUE(velocity.faults.at("cam0").empty()) << "velocity noise is not a fault";
}

TEST(SimCameraFaults, LossAndDarknessAreListedFrameByFrame) {
  const SimRun r = simulate("{scenario: urban, duration_s: 20, camera: {loss: [[3.0, 4.0]], darkness: [[6.0, 7.55]]}}",
                            {{"cam0", "camera"}}, "loss");
  std::set<Timestamp> emitted, dark_frames;
  for (const FeatureFrame* f : frames(r)) {
    emitted.insert(f->stamp);
    if (f->features.empty()) dark_frames.insert(f->stamp);
  }
  std::set<Timestamp> lost, dark;
  for (const Row& row : r.faults.at("cam0")) {
    if (row.kind == "loss") lost.insert(row.stamp);
    if (row.kind == "darkness") dark.insert(row.stamp);
  }
  EXPECT_EQ(lost.size(), 11u);  // frames at 3.0, 3.1, ..., 4.0
  for (Timestamp t : lost) EXPECT_FALSE(emitted.count(t));
  EXPECT_EQ(emitted.size() + lost.size(), 201u);
  EXPECT_EQ(dark, dark_frames);
  EXPECT_EQ(dark.size(), 16u);  // 6.0 .. 7.5
}

std::vector<const PointCloud*> clouds(const SimRun& r) {
  std::vector<const PointCloud*> out;
  for (const auto& m : r.data) {
    if (const auto* c = std::get_if<PointCloud>(&m.data)) out.push_back(c);
  }
  return out;
}

// A point's ray within its sweep: (column time, ring).
using RayKey = std::pair<float, std::uint16_t>;

std::map<RayKey, std::string> pointsByRay(const PointCloud& c) {
  std::map<RayKey, std::string> out;
  for (const LidarPoint& p : c.points) {
    std::string b(reinterpret_cast<const char*>(&p.x), 4 * sizeof(float));
    out[{p.time_offset_s, p.ring}] = b;
  }
  return out;
}

std::map<Timestamp, std::map<std::string, std::set<std::uint64_t>>> listedPoints(const std::vector<Row>& rows) {
  std::map<Timestamp, std::map<std::string, std::set<std::uint64_t>>> out;
  for (const Row& row : rows) out[row.stamp][row.kind].insert(row.ids.begin(), row.ids.end());
  return out;
}

// Spurious returns at their rate and a moving object, each differing from the clean sweeps
// exactly at the points it lists; each kind's list the same with the other kind on or off.
TEST(SimLidarFaults, SpuriousReturnsAndMovingObjectOnlyWhereListed) {
  const std::string base = "{scenario: urban, duration_s: 45, seed: 2, lidar: {columns: 256}, faults: {lidar: {";
  const std::string object = "moving_objects: [{t_s: 38, speed_mps: 3, ahead_m: 12, crossing_m: 30}]";
  const SimRun clean = simulate(base + "spurious_rate: 0}}}", {{"lidar0", "lidar"}}, "lidar_clean");
  const SimRun spurious = simulate(base + "spurious_rate: 0.01}}}", {{"lidar0", "lidar"}}, "lidar_spurious");
  const SimRun moving = simulate(base + "spurious_rate: 0, " + object + "}}}", {{"lidar0", "lidar"}}, "lidar_object");
  const SimRun both = simulate(base + "spurious_rate: 0.01, " + object + "}}}", {{"lidar0", "lidar"}}, "lidar_both");
  EXPECT_TRUE(clean.faults.at("lidar0").empty());
  // The object adds points on rays that hit nothing before, which moves later points' indices:
  // the spurious kind is compared ray by ray (the same rays, plus object rays).
  EXPECT_TRUE(sameRows(moving.faults.at("lidar0"), ofKinds(both.faults.at("lidar0"), {"moving_object"})));
  const auto rays = [](const SimRun& r, const std::string& kind) {
    std::set<std::pair<Timestamp, RayKey>> out;
    std::map<Timestamp, const PointCloud*> by_stamp;
    for (const PointCloud* c : clouds(r)) by_stamp[c->stamp] = c;
    for (const Row& row : ofKinds(r.faults.at("lidar0"), {kind})) {
      for (std::uint64_t i : row.ids) {
        const LidarPoint& p = by_stamp.at(row.stamp)->points.at(i);
        out.insert({row.stamp, {p.time_offset_s, p.ring}});
      }
    }
    return out;
  };
  const auto spurious_rays = rays(spurious, "spurious"), both_rays = rays(both, "spurious");
  const auto object_rays = rays(both, "moving_object");
  EXPECT_GT(spurious_rays.size(), 1000u);
  for (const auto& k : spurious_rays) EXPECT_TRUE(both_rays.count(k)) << "a spurious return lost to the object";
  for (const auto& k : both_rays) EXPECT_TRUE(spurious_rays.count(k) || object_rays.count(k));
  const auto reference = clouds(clean);
  for (const SimRun* x : {&spurious, &moving, &both}) {
    const auto listed = listedPoints(x->faults.at("lidar0"));
    const auto cs = clouds(*x);
    ASSERT_EQ(cs.size(), reference.size());
    size_t points = 0, n_spurious = 0, n_object = 0, object_sweeps = 0;
    for (size_t k = 0; k < cs.size(); ++k) {
      ASSERT_EQ(cs[k]->stamp, reference[k]->stamp);
      const auto it = listed.find(cs[k]->stamp);
      std::set<std::uint64_t> ids;
      if (it != listed.end()) {
        for (const auto& [kind, v] : it->second) {
          ids.insert(v.begin(), v.end());
          (kind == "spurious" ? n_spurious : n_object) += v.size();
          object_sweeps += kind == "moving_object";
        }
      }
      std::set<RayKey> listed_rays;
      for (std::uint64_t i : ids) {
        ASSERT_LT(i, cs[k]->points.size());
        listed_rays.insert({cs[k]->points[i].time_offset_s, cs[k]->points[i].ring});
      }
      const auto a = pointsByRay(*reference[k]), b = pointsByRay(*cs[k]);
      for (size_t i = 0; i < cs[k]->points.size(); ++i) {
        const LidarPoint& p = cs[k]->points[i];
        const RayKey key{p.time_offset_s, p.ring};
        if (ids.count(i)) {
          EXPECT_TRUE(!a.count(key) || a.at(key) != b.at(key)) << "a listed point is unchanged";
          continue;
        }
        ASSERT_TRUE(a.count(key)) << "an unlisted point that the clean sweep does not have";
        EXPECT_EQ(a.at(key), b.at(key)) << "an unlisted point differs, sweep " << k << " point " << i;
      }
      for (const auto& [key, bytes] : a) {
        if (!b.count(key)) {
          EXPECT_TRUE(it != listed.end() && it->second.count("moving_object")) << "a point vanished";
        }
      }
      points += cs[k]->points.size();
    }
    if (x != &moving) {
      EXPECT_NEAR(static_cast<double>(n_spurious) / points, 0.01, 0.001) << n_spurious << " / " << points;
    }
    if (x != &spurious) {
      EXPECT_GT(object_sweeps, 60u) << "the object is seen while it crosses (10 s)";
      EXPECT_LE(object_sweeps, 101u);
      EXPECT_GT(n_object, 20 * object_sweeps);
    }
  }
}

// Noise off: each listed object point lies on the box where the object's definition puts it at
// the point's time; every other point on the static scene.
TEST(SimLidarFaults, MovingObjectPointsLieOnTheBox) {
  const SimRun r = simulate(
      "{scenario: urban, duration_s: 45, noise: false, lidar: {columns: 512},"
      " faults: {lidar: {moving_objects: [{t_s: 38, speed_mps: 2, ahead_m: 10, crossing_m: 24, size_m: [4, 2, "
      "1.6]}]}}}",
      {{"lidar0", "lidar"}}, "lidar_box");
  const LidarSetup setup;
  const auto& traj = r.source->scenario().trajectory;
  const auto& world = r.source->scenario().world;
  const KinematicState x = traj.at(38.0);
  Eigen::Vector3d f = x.R_w_b * Eigen::Vector3d::UnitX();
  f.z() = 0;
  f.normalize();
  const Eigen::Vector3d u(-f.y(), f.x(), 0);
  const auto listed = listedPoints(r.faults.at("lidar0"));
  size_t on_box = 0, on_scene = 0;
  double worst_box = 0, worst_scene = 0;
  for (const PointCloud* c : clouds(r)) {
    const auto it = listed.find(c->stamp);
    const std::set<std::uint64_t> ids = it == listed.end() ? std::set<std::uint64_t>{} : it->second.at("moving_object");
    if (ids.empty() && std::fabs(toSeconds(c->stamp - kStart) - 38.0) > 7.0) continue;
    for (size_t i = 0; i < c->points.size(); i += (ids.empty() ? 211 : 1)) {
      const LidarPoint& p = c->points[i];
      const double t = toSeconds(c->stamp - kStart) + static_cast<double>(p.time_offset_s);
      const Eigen::Vector3d p_w = traj.poseAt(t) * (setup.T_b_l * Eigen::Vector3d(p.x, p.y, p.z));
      if (ids.count(i)) {
        const Eigen::Vector3d centre =
            Eigen::Vector3d(x.p_w_b.x(), x.p_w_b.y(), world.ground_z + 0.8) + 10.0 * f + (t - 38.0) * 2.0 * u;
        const Eigen::Vector3d q = p_w - centre;
        const Eigen::Vector3d b(std::fabs(q.dot(u)) - 2.0, std::fabs(q.dot(f)) - 1.0, std::fabs(q.z()) - 0.8);
        worst_box = std::max(worst_box, std::fabs(b.maxCoeff()));  // 0 on the surface
        EXPECT_LE(std::fabs(t - 38.0) * 2.0, 12.0 + 1e-6);
        ++on_box;
      } else if (i % 211 == 0) {
        worst_scene = std::max(worst_scene, world.distanceToSurface(p_w));
        ++on_scene;
      }
    }
  }
  EXPECT_GT(on_box, 2000u);
  EXPECT_GT(on_scene, 1000u);
  EXPECT_LT(worst_box, 1e-3);
  EXPECT_LT(worst_scene, 1e-3);
}

// The corridor: straight, >= 300 m of stretch on which a LiDAR (range 100 m) sees nothing but
// the two wall planes and the ground, and no pole, tree or other building within 100 m; the
// default route drives through it.
TEST(SimCorridor, StretchIsStraightWallsOnlyAndDriven) {
  for (const char* seed : {"1", "2", "3"}) {
    SCOPED_TRACE(std::string("seed ") + seed);
    SimSource source;
    // At heading 0 the streets and walls are axis-aligned boxes, which the checks below measure
    // (other headings turn the same world: SimSource's start-heading tests).
    source.configure(YAML::Load(std::string("{scenario: urban, corridor: true, start_heading_deg: 0, seed: ") + seed + "}"),
                     PluginContext{"source", "source", "", nullptr});
    source.open(SourceContext{});
    const Scenario& sc = source.scenario();
    const Corridor& c = sc.corridor;
    ASSERT_TRUE(c.present);
    EXPECT_NEAR((c.b - c.a).norm(), 600.0, 1e-9);
    EXPECT_GE(c.stretchEnd() - c.stretchStart(), 300.0);
    ASSERT_GE(c.t_enter_s, 30.0) << "not on the static start";
    ASSERT_GT(c.t_exit_s, c.t_enter_s);
    EXPECT_LT(c.t_exit_s, sc.duration_s) << "the default 1200 s drive through it";
    const Eigen::Vector2d d = c.axis(), left(-d.y(), d.x());
    const Eigen::Vector2d first = sc.trajectory.poseAt(c.t_enter_s).p.head<2>() - c.a;
    const Eigen::Vector2d last = sc.trajectory.poseAt(c.t_exit_s - 0.1).p.head<2>() - c.a;
    EXPECT_GE(std::fabs(last.dot(d) - first.dot(d)), 300.0) << "the vehicle drives the whole stretch";
    const LidarSetup lidar;
    size_t hits = 0, walls = 0;
    for (double t = c.t_enter_s; t < c.t_exit_s; t += 4.0) {
      const Pose T_w_l = sc.trajectory.poseAt(t) * lidar.T_b_l;
      const Eigen::Vector2d xy = T_w_l.p.head<2>();
      ASSERT_TRUE(c.inStretch(xy));
      for (const Cylinder& k : sc.world.cylinders) {
        ASSERT_GE(std::hypot(k.cx - xy.x(), k.cy - xy.y()) - k.r, 100.0) << "a pole or trunk within 100 m";
      }
      for (const Sphere& k : sc.world.spheres) {
        ASSERT_GE((k.c.head<2>() - xy).norm() - k.r, 100.0) << "a crown within 100 m";
      }
      for (const Box& b : sc.world.boxes) {
        const Eigen::Vector2d q = xy.cwiseMax(b.lo.head<2>()).cwiseMin(b.hi.head<2>());
        if ((q - xy).norm() >= 100.0) continue;
        const double lat0 = (b.lo.head<2>() - c.a).dot(left), lat1 = (b.hi.head<2>() - c.a).dot(left);
        EXPECT_NEAR(std::min(std::fabs(lat0), std::fabs(lat1)), c.half_width_m, 1e-9)
            << "a box within 100 m that is not a wall";
        EXPECT_GE(b.hi.z() - b.lo.z(), 30.0 - 1e-9);
      }
      for (int az = 0; az < 360; az += 3) {
        for (int el = -15; el <= 15; el += 2) {
          const double a = az * M_PI / 180.0, e = el * M_PI / 180.0;
          const Eigen::Vector3d dir(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
          RayHit hit;
          if (!source.caster().cast(T_w_l.p, dir, 100.0, hit)) continue;
          ++hits;
          const Eigen::Vector3d p = T_w_l.p + hit.t * dir;
          if (hit.kind == SurfaceKind::kGround) {
            EXPECT_NEAR(p.z(), sc.world.ground_z, 1e-9);
            continue;
          }
          ASSERT_EQ(hit.kind, SurfaceKind::kBuilding);
          EXPECT_NEAR(std::fabs((p.head<2>() - c.a).dot(left)), c.half_width_m, 1e-6) << "a hit off the wall planes";
          EXPECT_NEAR(hit.normal.head<2>().dot(d), 0.0, 1e-12);
          ++walls;
        }
      }
    }
    EXPECT_GT(hits, 10000u);
    EXPECT_GT(walls, hits / 3);
  }
}

TEST(SimCorridor, OnlyForTheUrbanScenario) {
  SimSource source;
  source.configure(YAML::Load("{scenario: mav, corridor: true}"), PluginContext{"source", "source", "", nullptr});
  try {
    source.open(SourceContext{});
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.keyPath(), "source.corridor");
  }
}

// A data set of all four sensors as `vilog sim` writes it (the lists beside it by writeExtras)
// reads back through the folder format to the same bytes with the lists deleted: the reader
// ignores them, so a run through the `folder` source cannot depend on them.
TEST(SimFaults, FolderReadsTheSameDataWithTheListsDeleted) {
  const std::vector<std::pair<std::string, std::string>> sensors{
      {"imu0", "imu"}, {"cam0", "camera"}, {"lidar0", "lidar"}, {"gnss0", "gnss"}};
  const SimRun r = simulate(
      "{scenario: urban, duration_s: 6, lidar: {columns: 64, loss: [[4, 4.5]]}, imu: {loss: [[5, 5.1]]},"
      " faults: {camera: {wrong_frame_rate: 0.5, track_jump_rate: 0.05}, lidar: {spurious_rate: 0.05,"
      " moving_objects: [{t_s: 3}]}}}",
      sensors, "folder");
  dataset::FolderWriter writer;
  writer.open(r.dir.string(), {{"imu0", dataset::SensorKind::kImu},
                               {"cam0", dataset::SensorKind::kCamera},
                               {"lidar0", dataset::SensorKind::kLidar},
                               {"gnss0", dataset::SensorKind::kGnss}});
  for (const auto& m : r.data) writer.write(m);
  writer.writeGroundTruth(r.source->groundTruth());
  writer.close();
  auto bytes = [](const fs::path& dir) {
    dataset::FolderReader reader;
    reader.open(dir.string());
    std::string out;
    Measurement m;
    while (reader.next(m)) test::appendBytes(m, out);
    return out;
  };
  const std::string with_lists = bytes(r.dir);
  std::string live;
  for (const auto& m : r.data) test::appendBytes(m, live);
  EXPECT_EQ(with_lists, live);
  size_t deleted = 0;
  for (const char* f : {"imu0_faults.csv", "cam0_faults.csv", "cam0_tracks.csv", "lidar0_faults.csv",
                        "gnss0_faults.csv", "gnss_outliers.csv", "truth.yaml"}) {
    deleted += fs::remove(r.dir / f);
  }
  EXPECT_EQ(deleted, 7u);
  EXPECT_EQ(bytes(r.dir), with_lists);
  // Every kind asked for is in the lists that were deleted.
  std::set<std::string> kinds;
  for (const auto& [sensor, rows] : r.faults) {
    for (const Row& row : rows) kinds.insert(sensor + ":" + row.kind);
  }
  for (const char* k : {"imu0:loss", "cam0:time_offset", "cam0:wrong_frame", "cam0:track_jump", "lidar0:loss",
                        "lidar0:spurious", "lidar0:moving_object"}) {
    EXPECT_TRUE(kinds.count(k)) << k;
  }
}

// GNSS and IMU: the multipath outliers are gnss_outliers.csv's; every fix or sample an outage or
// a loss removed is listed, and none of them is in the stream.
TEST(SimFaults, GnssAndImuListsMatchTheirStreams) {
  const SimRun r = simulate(
      "{scenario: urban, duration_s: 300, truth: {gnss0: {rate_hz: 10}},"
      " gnss: {outlier_rate: 0.05, outages: [[100, 130]],"
      " loss: [[200, 210]]}, imu: {loss: [[50, 51]]}}",
      {{"imu0", "imu"}, {"gnss0", "gnss"}}, "gnss");
  std::map<std::string, std::set<Timestamp>> emitted;
  for (const auto& m : r.data) emitted[m.sensor].insert(stampOf(m.data));
  std::map<std::string, std::set<Timestamp>> by_kind;
  for (const auto& [sensor, rows] : r.faults) {
    for (const Row& row : rows) {
      by_kind[sensor + ":" + row.kind].insert(row.stamp);
      if (row.kind == "multipath") {
        EXPECT_TRUE(emitted[sensor].count(row.stamp));
        EXPECT_GE(row.number(), 2.0 - 1e-9);
        EXPECT_LE(row.number(), 20.0 + 1e-9);
      } else {
        EXPECT_FALSE(emitted[sensor].count(row.stamp)) << sensor << " " << row.kind << " " << row.stamp;
      }
    }
  }
  EXPECT_EQ(by_kind["gnss0:outage"].size(), 300u);  // 30 s at 10 Hz
  EXPECT_EQ(by_kind["gnss0:loss"].size(), 100u);
  EXPECT_EQ(by_kind["imu0:loss"].size(), 201u);  // 50.000, 50.005, ..., 51.000 s
  EXPECT_EQ(emitted["gnss0"].size() + 400u, 2997u);
  std::ifstream csv(r.dir / "gnss_outliers.csv");
  std::set<Timestamp> outliers;
  std::string line;
  while (std::getline(csv, line)) {
    if (line.empty() || line[0] == '#') continue;
    outliers.insert(std::stoll(line.substr(line.find(',') + 1)));
  }
  EXPECT_EQ(outliers, by_kind["gnss0:multipath"]);
  const double share = static_cast<double>(outliers.size()) / emitted["gnss0"].size();
  EXPECT_NEAR(share, 0.05, 0.015);
}

// writeExtras() before the streams are read to their end regenerates the lists from the
// streams' seeds: the same files as after reading everything.
TEST(SimFaults, ListsOfUnfinishedStreamsAreRegenerated) {
  const std::string params =
      "{scenario: urban, duration_s: 8, lidar: {columns: 64}, faults: {camera: {track_jump_rate: 0.05}}}";
  const std::vector<std::pair<std::string, std::string>> sensors{{"cam0", "camera"}, {"lidar0", "lidar"}};
  const SimRun full = simulate(params, sensors, "regen_full");
  SimSource partial;
  partial.configure(YAML::Load(params), PluginContext{"source", "source", "", nullptr});
  SourceContext context;
  for (const auto& [name, plugin] : sensors) context.sensors.push_back(SensorRequest{name, plugin, "", YAML::Node()});
  partial.open(context);
  Measurement m;
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(partial.next(m));
  const fs::path dir = fs::temp_directory_path() / "vilog_sim_faults_regen_partial";
  fs::remove_all(dir);
  partial.writeExtras(dir.string());
  for (const char* f : {"cam0_faults.csv", "cam0_tracks.csv", "lidar0_faults.csv"}) {
    std::ifstream a(full.dir / f), b(dir / f);
    std::stringstream sa, sb;
    sa << a.rdbuf();
    sb << b.rdbuf();
    EXPECT_GT(sa.str().size(), 100u) << f;
    EXPECT_EQ(sa.str(), sb.str()) << f;
  }
}

// With every new kind off the data are those of the simulator before the faults existed: the
// hash of sim_stream_dump's 12 s of all four sensors with seed 7, as measured on the commit
// before them. (If the simulation changes on purpose, this hash changes with it.)
TEST(SimFaults, EveryKindOffGivesTheBytesOfBefore) {
  const fs::path file = fs::temp_directory_path() / "vilog_sim_faults_off.bin";
  const std::string off =
      "\"faults: {camera: {track_jump_rate: 0, track_switch_rate: 0, trigger_jitter_s: 0, velocity_noise_px_s: 0},"
      " lidar: {spurious_rate: 0}}, corridor: false, start_heading_deg: 0\"";
  ASSERT_EQ(std::system((std::string(SIM_STREAM_DUMP) + " " + file.string() + " 7 12 " + off).c_str()), 0);
  FILE* pipe = popen(("sha256sum " + file.string()).c_str(), "r");
  char buf[128] = {0};
  ASSERT_NE(fgets(buf, sizeof(buf), pipe), nullptr);
  pclose(pipe);
  EXPECT_EQ(std::string(buf).substr(0, 64), "c4ac1b1012d416f7616110ea641d00de16433d5a04d48272a57326dbc2371cbc");
}

TEST(SimFaults, BadFaultParametersNameTheirKey) {
  for (const auto& [yaml, key] : std::vector<std::pair<std::string, std::string>>{
           {"{faults: {camera: {wrong_frame_share: 0.5}}}", "source.faults.camera.wrong_frame_share"},
           {"{faults: {camera: {track_jump_rate: 0.7, track_switch_rate: 0.7}}}",
            "source.faults.camera.track_switch_rate"},
           {"{faults: {camera: {dt_steps: [[5, 0.1], [4, 0.2]]}}}", "source.faults.camera.dt_steps[1]"},
           {"{faults: {lidar: {moving_objects: [{t_s: 3, speed_mps: 0}]}}}",
            "source.faults.lidar.moving_objects[0].speed_mps"}}) {
    SimSource source;
    source.configure(YAML::Load(yaml), PluginContext{"source", "source", "", nullptr});
    SourceContext context;
    context.sensors.push_back(SensorRequest{"cam0", "camera", "", YAML::Node()});
    try {
      source.open(context);
      ADD_FAILURE() << "expected a ConfigError for " << yaml;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.keyPath(), key);
    }
  }
}

}  // namespace
}  // namespace vilog::sim

namespace vilog::sim {
namespace {

// The corridor turns with the world at another start heading: the drive between its entry and
// exit times stays on its stretch.
TEST(SimCorridor, TurnsWithTheStartHeading) {
  SimSource source;
  source.configure(YAML::Load("{scenario: urban, corridor: true, start_heading_deg: 37, seed: 1}"),
                   PluginContext{"source", "source", "", nullptr});
  source.open(SourceContext{});
  const Scenario& sc = source.scenario();
  const Corridor& c = sc.corridor;
  ASSERT_TRUE(c.present);
  const LidarSetup lidar;
  int inside = 0;
  for (double t = c.t_enter_s + 1.0; t < c.t_exit_s - 1.0; t += 2.0) {
    const Eigen::Vector2d xy = (sc.trajectory.poseAt(t) * lidar.T_b_l).p.head<2>();
    EXPECT_TRUE(c.inStretch(xy)) << "t = " << t;
    ++inside;
  }
  EXPECT_GT(inside, 50);
}

}  // namespace
}  // namespace vilog::sim
