// FeatureTracker on the simulator's rendered frames (issue 13, "Rendered frames: tracks scored
// against the written flow the same way; F-RANSAC tested there"): mav in flight, EuRoC cam0's
// 752 × 480 radtan intrinsics, the frames and their truth file (<cam>_image_truth.csv) made by
// the sim source (rendered_sequence.h). The tracker knows nothing of the truth: its tracks are
// scored against the file afterwards.
//
// Scoring, as the graf test does with its homographies: a track is associated, at its first
// frame, with the visible landmark whose true pixel is nearest, when that is within 1 px (tracks
// with none are "other": corners of the texture that are no landmark, counted and printed). Per
// frame, a continued associated track's error is its pixel against where its previous pixel
// goes by the landmark's written flow, x_{k−1} + flow_{k−1} (≥ 95 % within 0.5 px, as graf);
// its distance to the landmark's true pixel on this frame is scored as well (the corner's
// detection offset included). The accumulated drift of the tracks that last from the first
// frames to the last, (x_k − x_first) − (uv_k − uv_first), is printed. The scene is 3-D, so
// the fundamental matrix is the model the RANSAC keeps: counted per frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>
#include <map>

#include "feature_tracker.h"
#include "rendered_sequence.h"

namespace vilog::camera {
namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(q * (v.size() - 1) + 0.5)))];
}

double cpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

struct FrameScore {
  int features = 0;
  int associated = 0;        // tracks on this frame associated with a landmark
  int continued = 0;         // associated, seen on the frame before, landmark visible on both
  int flow_within = 0;       // |x_k − (x_{k−1} + flow_{k−1})| ≤ 0.5 px
  int pixel_within = 0;      // |x_k − uv_k| ≤ 0.5 px
  int above_2px = 0;         // flow error > 2 px
  int landmark_hidden = 0;   // continued, but its landmark is not visible on this frame
};

struct SequenceRun {
  std::vector<FrameScore> frames;  // frame k ≥ 1
  std::vector<TrackerStats> stats;
  int new_tracks = 0, other_tracks = 0;
  std::vector<double> association_px;  // first-frame distance of associated tracks
  Eigen::Vector2d mean_offset_px = Eigen::Vector2d::Zero();  // mean of x_first − uv_first
  std::vector<double> drift_px;
  std::vector<double> flow_errors_px;
  double track_cpu_s = 0.0;
};

SequenceRun trackAndScore(const testing::RenderedSequence& seq) {
  FeatureTracker tracker(seq.camera, FeatureTrackerOptions{});
  SequenceRun run;
  std::map<std::uint64_t, std::uint32_t> landmark_of;  // associated tracks
  std::map<std::uint64_t, int> first_frame;
  std::map<std::uint64_t, Eigen::Vector2d> first_offset;  // x_first − uv_first
  std::map<std::uint64_t, Eigen::Vector2d> previous, last_offset;
  std::map<std::uint32_t, const testing::LandmarkTruth*> truth_before;
  for (std::size_t k = 0; k < seq.frames.size(); ++k) {
    const Image& image = seq.frames[k];
    const auto rows = seq.truth.find(image.stamp);
    EXPECT_NE(rows, seq.truth.end()) << "no truth rows for frame " << image.stamp;
    std::map<std::uint32_t, const testing::LandmarkTruth*> truth_now;
    if (rows != seq.truth.end()) {
      for (const auto& row : rows->second) truth_now[row.landmark] = &row;
    }
    const double t0 = cpuSeconds();
    const FeatureFrame out = tracker.track(image);
    run.track_cpu_s += cpuSeconds() - t0;
    run.stats.push_back(tracker.lastStats());
    FrameScore score;
    score.features = static_cast<int>(out.features.size());
    std::map<std::uint64_t, Eigen::Vector2d> current;
    for (const Feature& f : out.features) {
      current[f.id] = f.uv;
      if (!first_frame.count(f.id)) {
        first_frame[f.id] = static_cast<int>(k);
        ++run.new_tracks;
        const testing::LandmarkTruth* nearest = nullptr;
        double best = 1.0;
        for (const auto& [id, row] : truth_now) {
          const double d = (row->uv - f.uv).norm();
          if (d <= best) best = d, nearest = row;
        }
        if (nearest == nullptr) {
          ++run.other_tracks;
        } else {
          landmark_of[f.id] = nearest->landmark;
          first_offset[f.id] = f.uv - nearest->uv;
          run.association_px.push_back(best);
        }
      }
      const auto a = landmark_of.find(f.id);
      if (a == landmark_of.end()) continue;
      ++score.associated;
      const auto p = previous.find(f.id);
      if (p == previous.end()) continue;
      const auto now = truth_now.find(a->second);
      const auto before = truth_before.find(a->second);
      if (now == truth_now.end()) {
        ++score.landmark_hidden;
        continue;
      }
      if (before == truth_before.end() || !before->second->flow_px.allFinite()) continue;
      ++score.continued;
      const double flow_error = (f.uv - (p->second + before->second->flow_px)).norm();
      run.flow_errors_px.push_back(flow_error);
      score.flow_within += flow_error <= 0.5;
      score.above_2px += flow_error > 2.0;
      score.pixel_within += (f.uv - now->second->uv).norm() <= 0.5;
      last_offset[f.id] = f.uv - now->second->uv;
    }
    if (k > 0) run.frames.push_back(score);
    previous.swap(current);
    truth_before.swap(truth_now);
  }
  for (const auto& [id, o] : first_offset) run.mean_offset_px += o / static_cast<double>(first_offset.size());
  for (const auto& [id, x] : previous) {
    const auto o = last_offset.find(id);
    if (first_frame.at(id) > 1 || o == last_offset.end()) continue;
    run.drift_px.push_back((o->second - first_offset.at(id)).norm());
  }
  return run;
}

TEST(RenderedFrames, TracksFollowTheWrittenFlowOnMavInFlight) {
  const double c0 = cpuSeconds();
  // mav in flight (a 60 s scenario: it lands in its last seconds), 30 frames from 40 s at the
  // simulator's 10 Hz, noise on (exposure noise σ 2 grey levels, trigger jitter).
  const testing::RenderedSequence seq =
      testing::renderSequence("{scenario: mav, duration_s: 60, start_s: 40, seed: 1, camera: {output: images}}",
                              testing::eurocCam0(), 30);
  const double render_cpu_s = cpuSeconds() - c0;
  ASSERT_EQ(seq.frames.size(), 30u);
  const SequenceRun run = trackAndScore(seq);

  int fewest_features = 1 << 30, fewest_continued = 1 << 30, fundamental = 0, homography = 0;
  double worst_flow = 1.0, worst_pixel = 1.0;
  int continued = 0, above_2px = 0, hidden = 0;
  for (std::size_t k = 0; k < run.frames.size(); ++k) {
    const FrameScore& s = run.frames[k];
    const double flow_share = s.continued > 0 ? double(s.flow_within) / s.continued : 0.0;
    const double pixel_share = s.continued > 0 ? double(s.pixel_within) / s.continued : 0.0;
    EXPECT_GE(s.features, 100) << "frame " << k + 1;
    // Enough scored tracks for a share to mean something (the scene's landmarks: most corners
    // the tracker keeps are other texture corners, unscored).
    EXPECT_GE(s.continued, 30) << "frame " << k + 1;
    EXPECT_GE(flow_share, 0.95) << "frame " << k + 1 << ": " << s.flow_within << " of " << s.continued;
    fewest_features = std::min(fewest_features, s.features);
    fewest_continued = std::min(fewest_continued, s.continued);
    worst_flow = std::min(worst_flow, flow_share);
    worst_pixel = std::min(worst_pixel, pixel_share);
    continued += s.continued, above_2px += s.above_2px, hidden += s.landmark_hidden;
  }
  double detected = 0.0, lost = 0.0;
  for (std::size_t k = 1; k < run.stats.size(); ++k) {
    const TrackerStats& t = run.stats[k];
    detected += t.detected;
    lost += t.lost_klt + t.rejected_patch + t.rejected_fb + t.rejected_ransac + t.rejected_spread;
    fundamental += run.stats[k].model == TrackModel::kFundamental;
    homography += run.stats[k].model == TrackModel::kHomography;
  }
  std::cout << "[ info ] rendered mav 752x480, 30 frames: fewest tracks on a frame " << fewest_features
            << ", fewest scored " << fewest_continued << "; worst frame " << worst_flow
            << " of its tracks within 0.5 px of x_{k-1} + flow, " << worst_pixel
            << " within 0.5 px of the true pixel; " << above_2px << " of " << continued << " > 2 px; "
            << run.other_tracks << " of " << run.new_tracks << " new tracks on no landmark (other); association median "
            << quantile(run.association_px, 0.5) << " px, mean offset ("
            << run.mean_offset_px.x() << ", " << run.mean_offset_px.y() << ") px; " << hidden << " continued onto a hidden landmark\n"
            << "[ info ] F kept on " << fundamental << ", H on " << homography << " of " << run.stats.size() - 1
            << " frames; " << run.drift_px.size() << " tracks over all frames, drift median "
            << quantile(run.drift_px, 0.5) << " px, 90 % " << quantile(run.drift_px, 0.9) << " px, max "
            << quantile(run.drift_px, 1.0) << " px; flow error median " << quantile(run.flow_errors_px, 0.5)
            << " px, 99 % " << quantile(run.flow_errors_px, 0.99) << " px\n"
            << "[ info ] CPU: rendering " << render_cpu_s << " s, tracking " << 1000.0 * run.track_cpu_s / seq.frames.size()
            << " ms a frame (mean); per frame " << lost / (run.stats.size() - 1) << " tracks ended, "
            << detected / (run.stats.size() - 1) << " started\n";
  // A 3-D scene under translation: F explains the tracks and H does not (by 0.9 × F's inliers).
  EXPECT_GE(fundamental, 9 * static_cast<int>(run.stats.size() - 1) / 10);
  // Drift: per-frame errors of up to the 0.5 px bound, independent from frame to frame, add up
  // as a random walk over the 29 steps (the graf test's bound).
  ASSERT_GE(run.drift_px.size(), 20u) << "tracks on landmarks that last the whole sequence";
  EXPECT_LE(quantile(run.drift_px, 0.5), 0.5 * std::sqrt(29.0));
}

}  // namespace
}  // namespace vilog::camera
