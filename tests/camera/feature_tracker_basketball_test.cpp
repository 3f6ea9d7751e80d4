// FeatureTracker on a real pair with independent motion (basketball1 → basketball2: hand-held
// camera, people moving; no ground truth): the continued tracks' displacements against an
// independent dense flow (cv::calcOpticalFlowFarneback, a polynomial-expansion method, not
// KLT), with the forward-backward check on and off.
#include <gtest/gtest.h>

#include <iostream>
#include <map>

#include <opencv2/video/tracking.hpp>

#include "feature_tracker.h"
#include "graf_sequence.h"

namespace vilog::camera {
namespace {

struct Agreement {
  int continued = 0, within_1px = 0, rejected_fb = 0;
};

Agreement agreement(const FeatureTrackerOptions& options) {
  const cv::Mat a = testing::loadGray("basketball1.png"), b = testing::loadGray("basketball2.png");
  cv::Mat flow;
  cv::calcOpticalFlowFarneback(a, b, flow, 0.5, 4, 15, 5, 7, 1.5, 0);
  FeatureTracker tracker(testing::pinholeCamera(a.cols, a.rows, 500.0), options);
  std::map<std::uint64_t, Eigen::Vector2d> first;
  for (const Feature& f : tracker.track(testing::toImage(a, fromSeconds(1.0))).features) first[f.id] = f.uv;
  const FeatureFrame second = tracker.track(testing::toImage(b, fromSeconds(1.04)));
  Agreement out;
  out.rejected_fb = tracker.lastStats().rejected_fb;
  for (const Feature& f : second.features) {
    const auto p = first.find(f.id);
    if (p == first.end()) continue;
    ++out.continued;
    const cv::Point2f d = flow.at<cv::Point2f>(cvRound(p->second.y()), cvRound(p->second.x()));
    out.within_1px += (f.uv - p->second - Eigen::Vector2d(d.x, d.y)).norm() <= 1.0;
  }
  return out;
}

TEST(Basketball, ContinuedTracksAgreeWithAnIndependentDenseFlow) {
  FeatureTrackerOptions checked;
  checked.ransac = false;  // the people move on their own: only the photometric checks here
  FeatureTrackerOptions unchecked = checked;
  unchecked.fb_threshold_px = 1e6;
  unchecked.max_patch_error = 255.0;
  const Agreement with = agreement(checked), without = agreement(unchecked);
  std::cout << "[ info ] basketball: " << with.within_1px << " of " << with.continued
            << " continued tracks within 1 px of Farneback's flow with the checks (" << with.rejected_fb
            << " FB rejections), " << without.within_1px << " of " << without.continued << " without\n";
  // The pair has little texture: at the default quality and spacing it holds fewer corners than
  // max_features (the count is in docs/benchmarks.md).
  EXPECT_GE(with.continued, 40);
  EXPECT_GE(with.within_1px, 0.95 * with.continued);
  // What the checks remove are tracks the dense flow disagrees with.
  EXPECT_GT(without.continued - without.within_1px, with.continued - with.within_1px);
  EXPECT_GT(with.rejected_fb, 0);
}

}  // namespace
}  // namespace vilog::camera
