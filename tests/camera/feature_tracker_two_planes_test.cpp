// FeatureTracker on a 3-D scene with a known answer, where a homography is wrong and the
// fundamental matrix is the model: graf1.png on two planes, its left half at 2 m in front of
// the whole picture at 6 m (occluding it), seen by a camera translating by (2, 0.5, 1) cm a
// frame (f = 600 px): the planes move by different homographies H = K (I − t e₃ᵀ / d) K⁻¹, a
// parallax of ~4 px a frame between them. A track's error is against its own plane's motion;
// tracks within 12 px of the occluding edge (where the patch holds both planes) are not scored.
// Injected: a patch moving across the epipolar lines (F-RANSAC must reject it).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>

#include <opencv2/imgproc.hpp>

#include "feature_tracker.h"
#include "graf_sequence.h"

namespace vilog::camera {
namespace {

using testing::apply;

constexpr double kFocal = 600.0;
constexpr double kNear = 2.0, kFar = 6.0;  // m
constexpr int kFrames = 31;
constexpr double kEdge = 400.0;  // the near plane is graf's x < 400 (in frame 0's pixels)

cv::Matx33d K() { return {kFocal, 0, 400, 0, kFocal, 320, 0, 0, 1}; }

cv::Vec3d translation(int k) { return cv::Vec3d(0.02, 0.005, 0.01) * k; }

// The homography of the plane z = d from frame 0 to frame k.
cv::Matx33d planeH(int k, double d) {
  const cv::Vec3d t = translation(k);
  const cv::Matx33d A(1, 0, -t[0] / d, 0, 1, -t[1] / d, 0, 0, 1 - t[2] / d);
  return K() * A * K().inv();
}

struct Scene {
  std::vector<cv::Mat> frames;
  std::vector<cv::Matx33d> near, far;
};

Scene twoPlanes() {
  const cv::Mat graf = testing::loadGray("graf1.png");
  cv::Mat left(graf.size(), CV_8UC1, cv::Scalar(0));
  left.colRange(0, static_cast<int>(kEdge)).setTo(255);
  Scene scene;
  for (int k = 0; k < kFrames; ++k) {
    scene.near.push_back(planeH(k, kNear));
    scene.far.push_back(planeH(k, kFar));
    const cv::Mat a = testing::warp(graf, scene.near.back(), graf.size());
    cv::Mat frame = testing::warp(graf, scene.far.back(), graf.size());
    const cv::Mat m = testing::warp(left, scene.near.back(), graf.size());
    a.copyTo(frame, m > 127);
    scene.frames.push_back(frame);
  }
  return scene;
}

struct Score {
  int continued = 0, scored = 0, within = 0, above_2px = 0;
  int from_patch = 0, from_patch_above_2px = 0;
  int fundamental_frames = 0;
};

// A 110 × 110 patch pasted at a place moving (−6, +5) px a frame on frames k0 … k1: across the
// epipolar lines (the scene moves along (2, 0.5) plus the zoom about the focus of expansion).
cv::Rect patchAt(int k, int k0) { return {560 - 6 * (k - k0), 120 + 5 * (k - k0), 110, 110}; }

Score run(const Scene& scene, const FeatureTrackerOptions& options, bool with_patch) {
  std::vector<cv::Mat> frames;
  for (const cv::Mat& f : scene.frames) frames.push_back(f.clone());
  const int k0 = 3, k1 = 27;
  if (with_patch) {
    const cv::Mat patch = testing::loadGray("graf1.png")(cv::Rect(100, 360, 110, 110)).clone();
    for (int k = k0; k <= k1; ++k) patch.copyTo(frames[k](patchAt(k, k0)));
  }
  FeatureTracker tracker(testing::pinholeCamera(800, 640, kFocal), options);
  Score score;
  std::map<std::uint64_t, cv::Point2d> previous;
  for (int k = 0; k < kFrames; ++k) {
    const FeatureFrame out = tracker.track(testing::toImage(frames[k], fromSeconds(1.0 + 0.05 * k)));
    score.fundamental_frames += tracker.lastStats().model == TrackModel::kFundamental;
    std::map<std::uint64_t, cv::Point2d> current;
    for (const Feature& f : out.features) {
      const cv::Point2d x(f.uv.x(), f.uv.y());
      current[f.id] = x;
      const auto p = previous.find(f.id);
      if (p == previous.end()) continue;
      ++score.continued;
      // Its plane: where it was, taken back to frame 0 through the near plane.
      const double x0 = apply(scene.near[k - 1].inv(), p->second).x;
      const bool on_near = x0 < kEdge - 12.0;
      const bool on_far = x0 > kEdge + 12.0 * kFar / kNear;  // the far plane's edge moves slower
      double error = -1.0;
      if (on_near) error = cv::norm(x - apply(scene.near[k] * scene.near[k - 1].inv(), p->second));
      if (on_far) error = cv::norm(x - apply(scene.far[k] * scene.far[k - 1].inv(), p->second));
      const cv::Rect r = patchAt(k - 1, k0);
      // On the patch at k − 1 (it is pasted over the scene: a pixel inside it is the patch's).
      const bool in_patch = with_patch && k - 1 >= k0 && k - 1 < k1 && r.contains(cv::Point(p->second));
      if (in_patch) {
        ++score.from_patch;
        score.from_patch_above_2px += !(error >= 0.0 && error <= 2.0);
        continue;
      }
      if (error < 0.0) continue;
      ++score.scored;
      score.within += error <= 0.5;
      score.above_2px += error > 2.0;
    }
    previous.swap(current);
  }
  return score;
}

class TwoPlanes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scene_ = twoPlanes(); }
  static Scene scene_;
};
Scene TwoPlanes::scene_;

TEST_F(TwoPlanes, TracksFollowTheirPlaneAndFIsTheModel) {
  const Score s = run(scene_, FeatureTrackerOptions{}, false);
  std::cout << "[ info ] two planes: " << s.continued << " continued tracks, " << s.scored << " scored, "
            << double(s.within) / s.scored << " within 0.5 px, " << s.above_2px << " > 2 px; F kept on "
            << s.fundamental_frames << " of 30 frames\n";
  EXPECT_GE(s.continued, 100 * 30);
  EXPECT_GE(s.within, 0.95 * s.scored);
  // The homography cannot hold both planes: F is kept.
  EXPECT_GE(s.fundamental_frames, 28);
}

TEST_F(TwoPlanes, FundamentalRansacRejectsAPatchMovingAcrossTheEpipolarLines) {
  FeatureTrackerOptions unchecked;
  unchecked.ransac = false;
  const Score with = run(scene_, FeatureTrackerOptions{}, true);
  const Score without = run(scene_, unchecked, true);
  std::cout << "[ info ] two planes, moving patch: tracks continued from it and off " << with.from_patch_above_2px
            << " with RANSAC (F on " << with.fundamental_frames << " frames), " << without.from_patch_above_2px
            << " without (" << with.from_patch << " and " << without.from_patch << " continued from it)\n";
  EXPECT_GT(without.from_patch_above_2px, 40);
  EXPECT_EQ(with.from_patch_above_2px, 0);
  EXPECT_GE(with.within, 0.95 * with.scored);
}

}  // namespace
}  // namespace vilog::camera
