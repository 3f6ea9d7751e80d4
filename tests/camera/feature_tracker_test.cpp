// FeatureTracker on real texture with a known answer: graf1.png warped through 30 homographies
// from the identity to H13 (graf_sequence.h). Per frame, a continued track's error is its pixel
// against the true motion of its previous pixel, H_k H_{k−1}⁻¹ x_{k−1} (issue 13: ≥ 100 tracks
// a frame, 95 % within 0.5 px); the accumulated drift of the long tracks against H_k applied to
// their first pixel is printed. Injected outliers: a patch pasted at a moving place (it moves
// rigidly, so KLT and the forward-backward check follow it: the homography RANSAC must reject
// it) and a block of fresh noise every frame (KLT follows nothing there: the forward-backward
// check must reject it), each against a control run without that check.
#include "feature_tracker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <functional>
#include <map>
#include <set>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "graf_sequence.h"
#include "vilog/errors.h"

namespace vilog::camera {
namespace {

using testing::apply;
using testing::grafPath;
using testing::loadGray;
using testing::toImage;
using testing::warp;

constexpr double kFrameDt = 0.05;  // 20 Hz

Timestamp stampOfFrame(int k) { return fromSeconds(1.0 + k * kFrameDt); }

// Per-frame scoring of continued tracks against the true motion.
struct FrameScore {
  int features = 0;
  int continued = 0;
  int within_half_px = 0;
  int above_2px = 0;     // off the true motion by more than twice the RANSAC threshold
  int from_region = 0;   // continued from inside the injected region (its interior)
  int from_region_above_2px = 0;
};

// The injected region's interior on frame k (nothing when there is none).
using Region = std::function<bool(int k, const cv::Point2d& x)>;

// What a run over the sequence gave.
struct SequenceRun {
  std::vector<FrameScore> frames;           // frame k ≥ 1
  std::vector<TrackerStats> stats;          // frame k ≥ 0
  std::vector<double> drift_px;             // tracks seen from frame ≤ 1 to the last frame
  std::vector<FeatureFrame> outputs;
};

// Tracks the sequence `frames` (frame k made by path[k]); `region(k, x)` says whether a pixel of
// frame k lies inside an injected region (a track continued from there is counted apart).
SequenceRun trackSequence(const std::vector<cv::Mat>& frames, const std::vector<cv::Matx33d>& path,
                          const FeatureTrackerOptions& options, const Region& region = {}) {
  FeatureTracker tracker(testing::pinholeCamera(frames[0].cols, frames[0].rows, 600.0), options);
  SequenceRun run;
  std::map<std::uint64_t, cv::Point2d> previous;
  std::map<std::uint64_t, std::pair<int, cv::Point2d>> first;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const FeatureFrame out = tracker.track(toImage(frames[k], stampOfFrame(static_cast<int>(k))));
    run.stats.push_back(tracker.lastStats());
    std::map<std::uint64_t, cv::Point2d> current;
    FrameScore score;
    score.features = static_cast<int>(out.features.size());
    for (const Feature& f : out.features) {
      const cv::Point2d x(f.uv.x(), f.uv.y());
      current[f.id] = x;
      if (!first.count(f.id)) first[f.id] = {static_cast<int>(k), x};
      const auto p = previous.find(f.id);
      if (p == previous.end() || k == 0) continue;
      const cv::Point2d truth = apply(path[k] * path[k - 1].inv(), p->second);
      const double error = cv::norm(x - truth);
      ++score.continued;
      score.within_half_px += error <= 0.5;
      score.above_2px += error > 2.0;
      if (region && region(static_cast<int>(k) - 1, p->second)) {
        ++score.from_region;
        score.from_region_above_2px += error > 2.0;
      }
    }
    if (k > 0) run.frames.push_back(score);
    previous.swap(current);
    run.outputs.push_back(out);
  }
  const std::size_t last = frames.size() - 1;
  for (const auto& [id, x] : previous) {
    const auto& [k0, x0] = first.at(id);
    if (k0 > 1) continue;
    run.drift_px.push_back(cv::norm(x - apply(path[last] * path[k0].inv(), x0)));
  }
  return run;
}

std::vector<cv::Mat> grafFrames(const std::vector<cv::Matx33d>& path, const cv::Mat& graf) {
  std::vector<cv::Mat> frames;
  for (const cv::Matx33d& H : path) frames.push_back(warp(graf, H, graf.size()));
  return frames;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(q * (v.size() - 1) + 0.5)))];
}

class GrafSequence : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    graf_ = loadGray("graf1.png");
    path_ = grafPath(30);
    frames_ = grafFrames(path_, graf_);
  }
  static cv::Mat graf_;
  static std::vector<cv::Matx33d> path_;
  static std::vector<cv::Mat> frames_;
};
cv::Mat GrafSequence::graf_;
std::vector<cv::Matx33d> GrafSequence::path_;
std::vector<cv::Mat> GrafSequence::frames_;

TEST_F(GrafSequence, PathIsAHomographyThroughout) {
  for (const cv::Matx33d& H : path_) EXPECT_GT(cv::determinant(H), 0.1);
  EXPECT_LT(cv::norm(path_.back() - testing::loadH13()), 1e-12);
}

TEST_F(GrafSequence, TracksFollowTheTrueMotion) {
  const SequenceRun run = trackSequence(frames_, path_, FeatureTrackerOptions{});
  int worst_continued = 1 << 30;
  double worst_fraction = 1.0;
  for (std::size_t k = 0; k < run.frames.size(); ++k) {
    const FrameScore& s = run.frames[k];
    const double fraction = s.continued > 0 ? double(s.within_half_px) / s.continued : 0.0;
    EXPECT_GE(s.continued, 100) << "frame " << k + 1;
    EXPECT_GE(fraction, 0.95) << "frame " << k + 1 << ": " << s.within_half_px << " of " << s.continued;
    worst_continued = std::min(worst_continued, s.continued);
    worst_fraction = std::min(worst_fraction, fraction);
  }
  // A planar scene: the homography is the model kept once the motion is more than a shift.
  int homography_frames = 0;
  for (const TrackerStats& s : run.stats) homography_frames += s.model == TrackModel::kHomography;
  EXPECT_GE(homography_frames, 28);
  ASSERT_FALSE(run.drift_px.empty());
  // Drift: per-frame errors of up to the 0.5 px bound, independent from frame to frame, add up
  // as a random walk: 0.5 px × √30 after the 30 steps is what the per-frame bound allows.
  EXPECT_LE(quantile(run.drift_px, 0.5), 0.5 * std::sqrt(30.0));
  EXPECT_GE(run.drift_px.size(), 50u) << "tracks that last the whole sequence";
  std::cout << "[ info ] graf 30 steps: fewest continued tracks " << worst_continued
            << ", worst fraction within 0.5 px " << worst_fraction << "; " << run.drift_px.size()
            << " tracks over all 30 frames, drift median " << quantile(run.drift_px, 0.5) << " px, 90 % "
            << quantile(run.drift_px, 0.9) << " px, max " << quantile(run.drift_px, 1.0) << " px\n";
}

// A 130 × 130 patch of graf pasted at a place moving against the warp (7 px a frame to the
// left, 4 down): rigid, so KLT follows it and the forward-backward check passes it.
constexpr int kPatch = 130;
cv::Rect patchAt(int k, int k0) { return {500 - 7 * (k - k0), 150 + 4 * (k - k0), kPatch, kPatch}; }

void pastePatch(std::vector<cv::Mat>& frames, const cv::Mat& graf, int k0, int k1) {
  const cv::Mat patch = graf(cv::Rect(100, 360, kPatch, kPatch));
  for (int k = k0; k <= k1; ++k) patch.copyTo(frames[k](patchAt(k, k0)));
}

// The patch's interior on frame k (frames k0 … k1 − 1: it moves on to the next one).
Region patchInterior(int k0, int k1) {
  return [=](int k, const cv::Point2d& x) {
    if (k < k0 || k >= k1) return false;
    const cv::Rect r = patchAt(k, k0);
    return x.x > r.x + 12 && x.y > r.y + 12 && x.x < r.br().x - 12 && x.y < r.br().y - 12;
  };
}

TEST_F(GrafSequence, HomographyRansacRejectsAPatchMovingAgainstTheScene) {
  std::vector<cv::Mat> frames;
  for (const cv::Mat& f : frames_) frames.push_back(f.clone());
  pastePatch(frames, graf_, 3, 27);
  FeatureTrackerOptions checked;
  FeatureTrackerOptions unchecked;
  unchecked.ransac = false;
  const SequenceRun with = trackSequence(frames, path_, checked, patchInterior(3, 27));
  const SequenceRun without = trackSequence(frames, path_, unchecked, patchInterior(3, 27));
  int bad_with = 0, bad_without = 0, all_bad_with = 0, rejected = 0;
  for (std::size_t k = 0; k < with.frames.size(); ++k) {
    bad_with += with.frames[k].from_region_above_2px;
    bad_without += without.frames[k].from_region_above_2px;
    all_bad_with += with.frames[k].above_2px;
    rejected += with.stats[k + 1].rejected_ransac;
  }
  std::cout << "[ info ] moving patch: tracks continued from it and > 2 px off the scene's motion " << bad_with
            << " with RANSAC, " << bad_without << " without; " << rejected << " rejected by RANSAC; "
            << all_bad_with << " tracks > 2 px off anywhere with RANSAC\n";
  // The control: without the check the patch's tracks come through (the injection works; the
  // patch's interior holds a few features at min_distance_px on each of its 24 frames).
  EXPECT_GT(bad_without, 40);
  // With it they are rejected (none gets through), as RANSAC's rejections show.
  EXPECT_EQ(bad_with, 0);
  EXPECT_GE(rejected, bad_without);
}

// A 160 × 160 block of fresh uniform noise every frame: corners are found there, but nothing
// inside moves consistently, so the backward KLT does not return. (Its border is another
// matter: the block's edge is fixed in the image, a consistent wrong motion for RANSAC.)
const cv::Rect kNoise(280, 240, 160, 160);

void noiseBlock(std::vector<cv::Mat>& frames, int k0, int k1) {
  cv::RNG rng(7);
  for (int k = k0; k <= k1; ++k) {
    cv::Mat block = frames[k](kNoise);
    rng.fill(block, cv::RNG::UNIFORM, 0, 256);
  }
}

Region noiseInterior(int k0, int k1) {
  return [=](int k, const cv::Point2d& x) {
    return k >= k0 && k < k1 && x.x > kNoise.x + 12 && x.y > kNoise.y + 12 && x.x < kNoise.br().x - 12 &&
           x.y < kNoise.br().y - 12;
  };
}

TEST_F(GrafSequence, ForwardBackwardAndPatchChecksRejectARegionThatChangesEveryFrame) {
  std::vector<cv::Mat> frames;
  for (const cv::Mat& f : frames_) frames.push_back(f.clone());
  noiseBlock(frames, 3, 27);
  // RANSAC off in all runs: what is rejected here is the photometric checks' doing. The control
  // has neither; then the forward-backward check alone; then both (the defaults).
  FeatureTrackerOptions none;
  none.ransac = false;
  none.fb_threshold_px = 1e6;
  none.max_patch_error = 255.0;
  FeatureTrackerOptions fb_only = none;
  fb_only.fb_threshold_px = FeatureTrackerOptions{}.fb_threshold_px;
  FeatureTrackerOptions both = fb_only;
  both.max_patch_error = FeatureTrackerOptions{}.max_patch_error;
  struct Count {
    int bad = 0, continued = 0, rejected_fb = 0, rejected_patch = 0;
  };
  auto count = [&](const FeatureTrackerOptions& o) {
    const SequenceRun run = trackSequence(frames, path_, o, noiseInterior(3, 27));
    Count c;
    for (std::size_t k = 0; k < run.frames.size(); ++k) {
      c.bad += run.frames[k].from_region_above_2px;
      c.continued += run.frames[k].from_region;
      c.rejected_fb += run.stats[k + 1].rejected_fb;
      c.rejected_patch += run.stats[k + 1].rejected_patch;
    }
    return c;
  };
  const Count c_none = count(none), c_fb = count(fb_only), c_both = count(both);
  std::cout << "[ info ] noise block: tracks continued from its interior and > 2 px off: " << c_none.bad
            << " with no check, " << c_fb.bad << " with the FB check (" << c_fb.rejected_fb << " rejected), "
            << c_both.bad << " with FB and patch checks (" << c_both.rejected_fb << " FB, " << c_both.rejected_patch
            << " patch rejections; " << c_both.continued << " continued at all)\n";
  EXPECT_GT(c_none.bad, 100);
  // The forward-backward check alone removes most of them; with the patch check, none is left.
  EXPECT_LE(c_fb.bad, c_none.bad / 2);
  EXPECT_EQ(c_both.bad, 0);
}

TEST_F(GrafSequence, BothChecksTogetherKeepTheBoundWithBothInjections) {
  std::vector<cv::Mat> frames;
  for (const cv::Mat& f : frames_) frames.push_back(f.clone());
  pastePatch(frames, graf_, 3, 27);
  noiseBlock(frames, 3, 27);
  const SequenceRun run = trackSequence(frames, path_, FeatureTrackerOptions{});
  for (std::size_t k = 0; k < run.frames.size(); ++k) {
    const FrameScore& s = run.frames[k];
    EXPECT_GE(s.continued, 100) << "frame " << k + 1;
    EXPECT_GE(double(s.within_half_px), 0.95 * s.continued) << "frame " << k + 1;
  }
}

// graf1 shifted by (2.5, −1.5) px a frame: ids, velocities, the spreading, the first frame.
class ShiftedGraf : public ::testing::Test {
 protected:
  static std::vector<cv::Mat> frames(int n, const cv::Point2d& step) {
    const cv::Mat graf = loadGray("graf1.png");
    std::vector<cv::Mat> out;
    for (int k = 0; k < n; ++k) {
      const cv::Matx23d A(1, 0, step.x * k, 0, 1, step.y * k);
      cv::Mat dst;
      cv::warpAffine(graf, dst, cv::Mat(A), graf.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
      out.push_back(dst);
    }
    return out;
  }
};

TEST_F(ShiftedGraf, VelocitiesAreTheShiftOverTheFrameTime) {
  const cv::Point2d step(2.5, -1.5);
  const std::vector<cv::Mat> seq = frames(6, step);
  FeatureTracker tracker(testing::pinholeCamera(seq[0].cols, seq[0].rows, 600.0), FeatureTrackerOptions{});
  std::set<std::uint64_t> seen;
  for (int k = 0; k < 6; ++k) {
    const FeatureFrame out = tracker.track(toImage(seq[k], stampOfFrame(k)));
    int within = 0, continued = 0;
    for (const Feature& f : out.features) {
      if (!seen.count(f.id)) {
        EXPECT_EQ(f.velocity_px, Eigen::Vector2d::Zero()) << "a new track has no velocity yet";
        continue;
      }
      ++continued;
      const Eigen::Vector2d truth(step.x / kFrameDt, step.y / kFrameDt);
      within += (f.velocity_px - truth).norm() * kFrameDt <= 0.5;  // the 0.5 px of a frame
    }
    for (const Feature& f : out.features) seen.insert(f.id);
    if (k == 0) {
      EXPECT_EQ(continued, 0);
      EXPECT_EQ(out.stamp, stampOfFrame(0));
      EXPECT_EQ(out.width, seq[0].cols);
    } else {
      EXPECT_GE(continued, 100);
      EXPECT_GE(within, 0.95 * continued) << "frame " << k;
    }
  }
}

TEST_F(ShiftedGraf, IdsAreStableAndARestartedTrackGetsANewId) {
  const std::vector<cv::Mat> seq = frames(8, {1.0, 0.5});
  // Frame 4: the left half blacked out; its tracks end, and new ones start there on frame 5.
  cv::Mat dark = seq[4].clone();
  dark.colRange(0, dark.cols / 2).setTo(0);
  FeatureTrackerOptions options;
  FeatureTracker tracker(testing::pinholeCamera(seq[0].cols, seq[0].rows, 600.0), options);
  std::map<std::uint64_t, int> last_frame;  // id → the last frame it was seen
  std::uint64_t max_id = 0;
  std::set<std::uint64_t> left_before;
  for (int k = 0; k < 8; ++k) {
    const FeatureFrame out = tracker.track(toImage(k == 4 ? dark : seq[k], stampOfFrame(k)));
    std::set<std::uint64_t> ids;
    std::uint64_t frame_max_old = 0;
    for (const Feature& f : out.features) {
      EXPECT_TRUE(ids.insert(f.id).second) << "id " << f.id << " twice on frame " << k;
      EXPECT_GE(f.id, 1u);
      const auto it = last_frame.find(f.id);
      if (it != last_frame.end()) {
        // A continuing id was on the frame just before: an ended track never comes back.
        EXPECT_EQ(it->second, k - 1) << "id " << f.id << " came back on frame " << k;
        frame_max_old = std::max(frame_max_old, f.id);
      } else {
        EXPECT_GT(f.id, max_id) << "a new track reuses id " << f.id;
      }
    }
    for (const Feature& f : out.features) {
      last_frame[f.id] = k;
      max_id = std::max(max_id, f.id);
      if (k == 3 && f.uv.x() < seq[0].cols / 2 - 40) left_before.insert(f.id);
    }
    if (k == 4) {
      // None of the left half's tracks survives the dark frame.
      for (const Feature& f : out.features) EXPECT_EQ(left_before.count(f.id), 0u) << f.id;
      EXPECT_GT(left_before.size(), 20u);
    }
    if (k == 5) {
      // The texture is back: the left half is tracked again, under new ids.
      int left_new = 0;
      for (const Feature& f : out.features) {
        if (f.uv.x() < seq[0].cols / 2 - 40) {
          EXPECT_EQ(left_before.count(f.id), 0u);
          ++left_new;
        }
      }
      EXPECT_GT(left_new, 20);
    }
  }
}

TEST_F(ShiftedGraf, FeaturesKeepTheirDistanceAndTheCap) {
  const std::vector<cv::Mat> seq = frames(5, {2.0, 1.0});
  FeatureTrackerOptions options;
  options.max_features = 120;
  options.min_distance_px = 25.0;
  FeatureTracker tracker(testing::pinholeCamera(seq[0].cols, seq[0].rows, 600.0), options);
  for (int k = 0; k < 5; ++k) {
    const FeatureFrame out = tracker.track(toImage(seq[k], stampOfFrame(k)));
    EXPECT_LE(out.features.size(), 120u);
    EXPECT_GE(out.features.size(), 100u);
    double closest = 1e9;
    for (std::size_t i = 0; i < out.features.size(); ++i) {
      for (std::size_t j = i + 1; j < out.features.size(); ++j) {
        closest = std::min(closest, (out.features[i].uv - out.features[j].uv).norm());
      }
    }
    // New corners keep min_distance; continued tracks were spread on their previous pixels and
    // move alike, so the mask's disc (rounded to whole pixels) bounds them too.
    EXPECT_GE(closest, 25.0 - 1.5) << "frame " << k;
  }
}

// The tracker's own Shi–Tomasi (computed only where the mask is open) against
// cv::goodFeaturesToTrack on the first frame, where the mask is the border band only.
TEST(FeatureTracker, FirstCornersAreGoodFeaturesToTrack) {
  const cv::Mat gray = loadGray("graf1.png");
  FeatureTrackerOptions options;
  FeatureTracker tracker(testing::pinholeCamera(gray.cols, gray.rows, 600.0), options);
  const FeatureFrame out = tracker.track(toImage(gray, fromSeconds(1.0)));
  cv::Mat mask(gray.size(), CV_8UC1, cv::Scalar(0));
  const int b = options.border_px;
  mask(cv::Rect(b, b, gray.cols - 2 * b, gray.rows - 2 * b)).setTo(255);
  std::vector<cv::Point2f> reference;
  cv::goodFeaturesToTrack(gray, reference, options.max_features, options.quality_level, options.min_distance_px, mask);
  ASSERT_EQ(out.features.size(), reference.size());
  int same = 0;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    same += (out.features[i].uv - Eigen::Vector2d(reference[i].x, reference[i].y)).norm() < 0.5;
  }
  // The same corners in the same order (float sums in another order may swap a near tie).
  EXPECT_GE(same, static_cast<int>(0.95 * reference.size())) << same << " of " << reference.size();
}

TEST(FeatureTracker, BgrImagesTrackAsTheirGrey) {
  const cv::Mat bgr = cv::imread(std::string(VILOG_SHARED_DATA_DIR) + "/images/graf1.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(bgr.empty());
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  Image color;
  color.stamp = fromSeconds(2.0);
  color.width = bgr.cols;
  color.height = bgr.rows;
  color.channels = 3;
  color.step = bgr.cols * 3 + 16;  // padded rows
  color.data.assign(static_cast<std::size_t>(color.step) * bgr.rows, 0);
  for (int r = 0; r < bgr.rows; ++r) std::copy(bgr.ptr(r), bgr.ptr(r) + bgr.cols * 3, color.data.begin() + r * color.step);
  const CameraModel camera = testing::pinholeCamera(bgr.cols, bgr.rows, 600.0);
  FeatureTracker a(camera, FeatureTrackerOptions{}), b(camera, FeatureTrackerOptions{});
  const FeatureFrame from_color = a.track(color);
  const FeatureFrame from_gray = b.track(toImage(gray, fromSeconds(2.0)));
  ASSERT_EQ(from_color.features.size(), from_gray.features.size());
  ASSERT_GE(from_color.features.size(), 100u);
  for (std::size_t i = 0; i < from_color.features.size(); ++i) {
    EXPECT_EQ(from_color.features[i].uv, from_gray.features[i].uv);
  }
}

TEST(FeatureTracker, BadImagesNameTheirStamp) {
  const CameraModel camera = testing::pinholeCamera(64, 48, 60.0);
  FeatureTracker tracker(camera, FeatureTrackerOptions{});
  cv::Mat m(48, 64, CV_8UC1, cv::Scalar(10));
  const Timestamp t = fromSeconds(12.25);
  const std::string stamp = formatSeconds(t);
  auto expectError = [&](const Image& image, const std::string& what) {
    try {
      tracker.track(image);
      ADD_FAILURE() << "no error for " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(stamp), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  Image wrong_size = toImage(cv::Mat(40, 64, CV_8UC1, cv::Scalar(10)), t);
  expectError(wrong_size, "does not match the intrinsics");
  Image empty = toImage(m, t);
  empty.data.clear();
  expectError(empty, "empty image");
  Image short_step = toImage(m, t);
  short_step.step = 60;
  expectError(short_step, "shorter than a row");
  Image short_data = toImage(m, t);
  short_data.data.resize(short_data.data.size() - 1);
  expectError(short_data, "step × height");
  Image channels = toImage(m, t);
  channels.channels = 2;
  expectError(channels, "channels");
  tracker.track(toImage(m, t));
  expectError(toImage(m, t), "not after the previous");
}

}  // namespace
}  // namespace vilog::camera
