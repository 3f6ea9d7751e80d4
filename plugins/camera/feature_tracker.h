#pragma once
#include <cstdint>
#include <memory>

#include "camera_model.h"
#include "vilog/measurements/feature_frame.h"
#include "vilog/measurements/image.h"

namespace vilog::camera {

/// The tracker's options (sensors.<camera>.tracker: see cameraParameters()).
struct FeatureTrackerOptions {
  int max_features = 150;          // tracks kept a frame; new corners fill up to it
  double min_distance_px = 30.0;   // between two features (the spreading mask's radius)
  double quality_level = 0.01;     // Shi–Tomasi: a corner's min eigenvalue over the best one's
  int window_px = 15;              // KLT window side (odd)
  int pyramid_levels = 3;          // KLT pyramid levels above the image (0: the image only)
  double fb_threshold_px = 0.5;    // forward-backward: |x − KLT⁻¹(KLT(x))| at most this
  double max_patch_error = 40.0;   // KLT's mean absolute grey difference of the window, 0 … 255
  bool ransac = true;              // the geometric check (off: KLT and the FB check only)
  double ransac_threshold_px = 1.0;  // in pixels of the undistorted pinhole of focal meanFocal()
  double ransac_confidence = 0.99;
  double homography_min_ratio = 0.9;  // H is chosen when its inliers ≥ this × F's (see below)
  int border_px = 10;              // corners are not detected nearer the image edge than this
};

/// Which geometric model the last frame's RANSAC kept.
enum class TrackModel { kNone, kFundamental, kHomography };

/// What happened to the tracks of the last frame (FeatureTracker::lastStats()).
struct TrackerStats {
  int previous = 0;          // tracks of the frame before
  int lost_klt = 0;          // KLT failed or left the image
  int rejected_patch = 0;    // the window's grey difference above max_patch_error
  int rejected_fb = 0;       // failed the forward-backward check
  int rejected_ransac = 0;   // outliers of the kept model
  int rejected_spread = 0;   // nearer than min_distance_px to an older track
  int tracked = 0;           // tracks continued into this frame
  int detected = 0;          // new tracks started on this frame
  TrackModel model = TrackModel::kNone;
  int fundamental_inliers = 0;
  int homography_inliers = 0;
};

/// The camera front end: 8-bit images in, feature frames (what the estimator takes) out. It
/// knows nothing of the graph.
///
/// A frame: the image (mono, or BGR converted to grey) is checked against the intrinsics'
/// size; its pyramid is built once (pyramid_levels, window_px) and kept for the next frame.
///  1. Pyramidal KLT (cv::calcOpticalFlowPyrLK) of the previous frame's tracks into this one,
///     then back (from where it arrived, no guess): a track ends when its KLT fails or leaves
///     the image, when the window's mean absolute grey difference at the end exceeds
///     max_patch_error (what it arrived at does not look like what it left: the coarse pyramid
///     levels can carry a track consistently both ways across a region whose content changed,
///     which the forward-backward check cannot see), or when the backward result misses its
///     start by more than fb_threshold_px.
///  2. RANSAC on the undistorted points (CameraModel::undistort, drawn as the pinhole of focal
///     meanFocal() about the image centre, so the threshold is in pixels): a fundamental matrix
///     (cv::findFundamentalMat, 3-D scenes) and a homography (cv::findHomography, where F is
///     degenerate: a planar scene or a pure rotation), both with OpenCV's USAC (LO-RANSAC:
///     plain RANSAC stops at the first minimal sample that explains enough at 0.99 confidence,
///     and a 4-point homography of nearby points can leave a tenth of good tracks outside). Model selection: H's inlier set is used
///     when H has at least homography_min_ratio × F's inliers, i.e. when a homography explains
///     about what F does (F then has freedom the data do not fix: outliers moving along their
///     epipolar lines pass it); otherwise F's. Fewer than 8 tracks: no check.
///  3. Spreading: the tracks, oldest first, each blank a disc of min_distance_px in a mask; a
///     track inside an older one's disc ends.
///  4. New Shi–Tomasi corners outside the mask and border_px from the edge, up to max_features
///     tracks: cv::goodFeaturesToTrack's rule (quality_level, min_distance_px, strongest first),
///     with the response computed only where the mask is open (a quarter of the image once the
///     tracks are spread) instead of over the whole image.
/// Output: every track with its id (new ids count up from 1, a track that ends never comes
/// back: a corner found again later is a new id), its distorted pixel, and its pixel velocity
/// (this frame's pixel minus the last one's over the stamps' difference; zero on a track's
/// first frame). An image with no trackable texture gives an empty frame.
class FeatureTracker {
 public:
  FeatureTracker(const CameraModel& camera, const FeatureTrackerOptions& options);
  ~FeatureTracker();
  FeatureTracker(FeatureTracker&&) noexcept;
  FeatureTracker& operator=(FeatureTracker&&) noexcept;

  /// The tracks on `image`. Throws InputError naming the stamp when the image does not fit the
  /// intrinsics (size), is empty, has a channel count other than 1 or 3, a step shorter than a
  /// row or data shorter than step × height, or a stamp not after the previous image's.
  FeatureFrame track(const Image& image);

  /// Forgets the tracks (the next image starts new ones; ids keep counting).
  void reset();

  const TrackerStats& lastStats() const;
  const FeatureTrackerOptions& options() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace vilog::camera
