#include "feature_tracker.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "vilog/errors.h"

namespace vilog::camera {
namespace {

std::string at(Timestamp stamp) { return "camera image at " + formatSeconds(stamp) + " s: "; }

// One track of the previous (and, after track(), the current) frame.
struct TrackPoint {
  std::uint64_t id = 0;
  cv::Point2f uv;
  int age = 0;  // frames it has been seen on, beyond its first
};

bool inside(const cv::Point2f& p, int width, int height, float margin) {
  return p.x >= margin && p.y >= margin && p.x < width - 1 - margin && p.y < height - 1 - margin;
}

// Shi–Tomasi corners as cv::goodFeaturesToTrack finds them (blockSize 3, Sobel 3: the smaller
// eigenvalue of the structure tensor summed over 3 × 3, 3 × 3 non-maximum suppression, a
// threshold of `quality` × the best response inside the mask, strongest first at least
// `min_distance` apart), but the response is computed only where the mask is open (and the
// pixel around it, for the suppression): the tracks' discs close most of the image, and
// cv::cornerMinEigenVal over the whole image was the larger part of a frame's time. Pixels on
// the image's outer row and column are not corners (their 3 × 3 sum would leave the image).
std::vector<cv::Point2f> detectCorners(const cv::Mat& gray, const cv::Mat& mask, int wanted, double quality,
                                       double min_distance) {
  const int rows = gray.rows, cols = gray.cols;
  if (rows < 5 || cols < 5) return {};
  cv::Mat dx, dy;
  cv::spatialGradient(gray, dx, dy, 3, cv::BORDER_REPLICATE);
  cv::Mat near_open;
  cv::dilate(mask, near_open, cv::Mat());
  // λ_min of [a b; b c], the sums over the 3 × 3 block (in Sobel units; the scale cancels in the
  // relative threshold).
  cv::Mat eig(gray.size(), CV_32F, cv::Scalar(0));
  double best = 0.0;
  for (int y = 2; y < rows - 2; ++y) {
    const unsigned char* open = near_open.ptr<unsigned char>(y);
    const unsigned char* m = mask.ptr<unsigned char>(y);
    float* e = eig.ptr<float>(y);
    for (int x = 2; x < cols - 2; ++x) {
      if (open[x] == 0) continue;
      double a = 0.0, b = 0.0, c = 0.0;
      for (int v = -1; v <= 1; ++v) {
        const short* gx = dx.ptr<short>(y + v);
        const short* gy = dy.ptr<short>(y + v);
        for (int u = -1; u <= 1; ++u) {
          const double ix = gx[x + u], iy = gy[x + u];
          a += ix * ix;
          b += ix * iy;
          c += iy * iy;
        }
      }
      const double half_diff = 0.5 * (a - c);
      const double lambda = 0.5 * (a + c) - std::sqrt(half_diff * half_diff + b * b);
      e[x] = static_cast<float>(lambda);
      if (m[x] != 0) best = std::max(best, lambda);
    }
  }
  if (!(best > 0.0)) return {};
  const float threshold = static_cast<float>(quality * best);
  struct Candidate {
    float value;
    int x, y;
  };
  std::vector<Candidate> candidates;
  for (int y = 2; y < rows - 2; ++y) {
    const unsigned char* m = mask.ptr<unsigned char>(y);
    const float* up = eig.ptr<float>(y - 1);
    const float* e = eig.ptr<float>(y);
    const float* down = eig.ptr<float>(y + 1);
    for (int x = 2; x < cols - 2; ++x) {
      const float v = e[x];
      if (m[x] == 0 || !(v >= threshold) || !(v > 0.0f)) continue;
      if (v < up[x - 1] || v < up[x] || v < up[x + 1] || v < e[x - 1] || v < e[x + 1] || v < down[x - 1] ||
          v < down[x] || v < down[x + 1]) {
        continue;
      }
      candidates.push_back({v, x, y});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    if (a.value != b.value) return a.value > b.value;
    return a.y != b.y ? a.y < b.y : a.x < b.x;
  });
  // Strongest first, at least min_distance from every one taken (a grid of min_distance cells).
  const double d2 = min_distance * min_distance;
  const int g = std::max(1, static_cast<int>(std::floor(min_distance)));
  const int gw = (gray.cols + g - 1) / g, gh = (gray.rows + g - 1) / g;
  std::vector<std::vector<cv::Point2f>> grid(static_cast<std::size_t>(gw) * gh);
  std::vector<cv::Point2f> corners;
  for (const Candidate& c : candidates) {
    if (static_cast<int>(corners.size()) >= wanted) break;
    const int gx = c.x / g, gy = c.y / g;
    bool near = false;
    for (int yy = std::max(0, gy - 1); yy <= std::min(gh - 1, gy + 1) && !near; ++yy) {
      for (int xx = std::max(0, gx - 1); xx <= std::min(gw - 1, gx + 1) && !near; ++xx) {
        for (const cv::Point2f& p : grid[static_cast<std::size_t>(yy) * gw + xx]) {
          const double dx = p.x - c.x, dy = p.y - c.y;
          if (dx * dx + dy * dy < d2) {
            near = true;
            break;
          }
        }
      }
    }
    if (near) continue;
    const cv::Point2f p(static_cast<float>(c.x), static_cast<float>(c.y));
    grid[static_cast<std::size_t>(gy) * gw + gx].push_back(p);
    corners.push_back(p);
  }
  return corners;
}

}  // namespace

struct FeatureTracker::State {
  CameraModel camera;
  FeatureTrackerOptions options;
  TrackerStats stats;
  std::uint64_t next_id = 1;
  std::optional<Timestamp> last_stamp;
  std::vector<cv::Mat> pyramid;  // the previous frame's
  std::vector<TrackPoint> tracks;
};

FeatureTracker::FeatureTracker(const CameraModel& camera, const FeatureTrackerOptions& options)
    : state_(std::make_unique<State>()) {
  state_->camera = camera;
  state_->options = options;
  if (options.window_px < 3 || options.window_px % 2 == 0) {
    throw ConfigError("tracker.window_px", "an odd number ≥ 3");
  }
}

FeatureTracker::~FeatureTracker() = default;
FeatureTracker::FeatureTracker(FeatureTracker&&) noexcept = default;
FeatureTracker& FeatureTracker::operator=(FeatureTracker&&) noexcept = default;

const TrackerStats& FeatureTracker::lastStats() const { return state_->stats; }
const FeatureTrackerOptions& FeatureTracker::options() const { return state_->options; }

void FeatureTracker::reset() {
  state_->tracks.clear();
  state_->pyramid.clear();
  state_->last_stamp.reset();
}

FeatureFrame FeatureTracker::track(const Image& image) {
  State& s = *state_;
  const FeatureTrackerOptions& o = s.options;
  const int width = s.camera.width(), height = s.camera.height();
  // The image against the intrinsics and its own layout.
  if (image.data.empty() || image.width <= 0 || image.height <= 0) {
    throw InputError(at(image.stamp) + "empty image");
  }
  if (image.width != width || image.height != height) {
    throw InputError(at(image.stamp) + std::to_string(image.width) + "×" + std::to_string(image.height) +
                     " does not match the intrinsics' " + std::to_string(width) + "×" + std::to_string(height));
  }
  if (image.channels != 1 && image.channels != 3) {
    throw InputError(at(image.stamp) + std::to_string(image.channels) + " channels (1 mono or 3 BGR)");
  }
  if (image.step < image.width * image.channels) {
    throw InputError(at(image.stamp) + "step " + std::to_string(image.step) + " shorter than a row (" +
                     std::to_string(image.width * image.channels) + " bytes)");
  }
  if (image.data.size() < static_cast<std::size_t>(image.step) * image.height) {
    throw InputError(at(image.stamp) + std::to_string(image.data.size()) + " bytes, step × height is " +
                     std::to_string(static_cast<std::size_t>(image.step) * image.height));
  }
  if (s.last_stamp && image.stamp <= *s.last_stamp) {
    throw InputError(at(image.stamp) + "stamp not after the previous image's (" + formatSeconds(*s.last_stamp) + " s)");
  }
  const cv::Mat raw(image.height, image.width, image.channels == 1 ? CV_8UC1 : CV_8UC3,
                    const_cast<std::uint8_t*>(image.data.data()), static_cast<std::size_t>(image.step));
  // A copy of its own: the pyramid kept for the next frame must not alias the caller's data.
  cv::Mat gray;
  if (image.channels == 3) {
    cv::cvtColor(raw, gray, cv::COLOR_BGR2GRAY);
  } else {
    raw.copyTo(gray);
  }
  const cv::Size window(o.window_px, o.window_px);
  std::vector<cv::Mat> pyramid;
  cv::buildOpticalFlowPyramid(gray, pyramid, window, o.pyramid_levels);

  TrackerStats stats;
  stats.previous = static_cast<int>(s.tracks.size());
  const double dt = s.last_stamp ? toSeconds(image.stamp - *s.last_stamp) : 0.0;

  // 1. KLT forward and backward.
  std::vector<TrackPoint> kept;
  std::vector<cv::Point2f> previous_uv;
  if (!s.tracks.empty() && !s.pyramid.empty()) {
    std::vector<cv::Point2f> p0, p1, p0_back;
    p0.reserve(s.tracks.size());
    for (const TrackPoint& t : s.tracks) p0.push_back(t.uv);
    const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
    std::vector<unsigned char> status, status_back;
    std::vector<float> error, error_back;
    cv::calcOpticalFlowPyrLK(s.pyramid, pyramid, p0, p1, status, error, window, o.pyramid_levels, criteria);
    // Backward from where forward arrived, with no guess (not the start: a guess there would
    // make the backward search converge back to it on any texture, and pass what it should test).
    cv::calcOpticalFlowPyrLK(pyramid, s.pyramid, p1, p0_back, status_back, error_back, window, o.pyramid_levels,
                             criteria);
    const double fb2 = o.fb_threshold_px * o.fb_threshold_px;
    for (std::size_t i = 0; i < p0.size(); ++i) {
      if (!status[i] || !inside(p1[i], width, height, 0.0f) || !s.camera.inImage({p1[i].x, p1[i].y})) {
        ++stats.lost_klt;
        continue;
      }
      // KLT's error: the mean absolute grey difference of the window at the end (0 … 255).
      if (!(error[i] <= o.max_patch_error)) {
        ++stats.rejected_patch;
        continue;
      }
      const cv::Point2f d = p0_back[i] - p0[i];
      if (!status_back[i] || !(d.x * d.x + d.y * d.y <= fb2)) {
        ++stats.rejected_fb;
        continue;
      }
      TrackPoint t = s.tracks[i];
      t.uv = p1[i];
      ++t.age;
      kept.push_back(t);
      previous_uv.push_back(p0[i]);
    }
  }

  // 2. RANSAC on the undistorted points, drawn as a pinhole of focal meanFocal().
  if (o.ransac && kept.size() >= 8) {
    const double f = s.camera.meanFocal();
    const double c_u = 0.5 * width, c_v = 0.5 * height;
    std::vector<cv::Point2f> a, b;
    std::vector<std::size_t> index;
    for (std::size_t i = 0; i < kept.size(); ++i) {
      const auto x0 = s.camera.undistort({previous_uv[i].x, previous_uv[i].y});
      const auto x1 = s.camera.undistort({kept[i].uv.x, kept[i].uv.y});
      if (!x0 || !x1) continue;  // outside the model: cannot be checked, dropped below
      a.emplace_back(static_cast<float>(f * x0->x() + c_u), static_cast<float>(f * x0->y() + c_v));
      b.emplace_back(static_cast<float>(f * x1->x() + c_u), static_cast<float>(f * x1->y() + c_v));
      index.push_back(i);
    }
    std::vector<unsigned char> keep(kept.size(), 0);
    if (a.size() >= 8) {
      std::vector<unsigned char> in_f, in_h;
      const cv::Mat F = cv::findFundamentalMat(a, b, cv::USAC_DEFAULT, o.ransac_threshold_px, o.ransac_confidence, in_f);
      const cv::Mat H = cv::findHomography(a, b, cv::USAC_DEFAULT, o.ransac_threshold_px, in_h, 2000, o.ransac_confidence);
      const int nf = F.empty() ? 0 : static_cast<int>(std::count(in_f.begin(), in_f.end(), 1));
      const int nh = H.empty() ? 0 : static_cast<int>(std::count(in_h.begin(), in_h.end(), 1));
      stats.fundamental_inliers = nf;
      stats.homography_inliers = nh;
      const bool use_h = nh > 0 && nh >= o.homography_min_ratio * nf;
      const std::vector<unsigned char>& in = use_h ? in_h : in_f;
      stats.model = use_h ? TrackModel::kHomography : (nf > 0 ? TrackModel::kFundamental : TrackModel::kNone);
      if (stats.model == TrackModel::kNone) {
        std::fill(keep.begin(), keep.end(), 1);  // no model found: nothing to check against
      } else {
        for (std::size_t j = 0; j < index.size(); ++j) keep[index[j]] = in[j];
      }
    } else {
      std::fill(keep.begin(), keep.end(), 1);
    }
    std::vector<TrackPoint> inliers;
    std::vector<cv::Point2f> inlier_previous;
    for (std::size_t i = 0; i < kept.size(); ++i) {
      if (keep[i]) {
        inliers.push_back(kept[i]);
        inlier_previous.push_back(previous_uv[i]);
      } else {
        ++stats.rejected_ransac;
      }
    }
    kept.swap(inliers);
    previous_uv.swap(inlier_previous);
  }

  // 3. Spreading: oldest first, each blanks its disc; a track in an older one's disc ends.
  cv::Mat mask(height, width, CV_8UC1, cv::Scalar(255));
  std::vector<std::size_t> order(kept.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return kept[i].age > kept[j].age; });
  const int radius = static_cast<int>(std::lround(o.min_distance_px));
  std::vector<TrackPoint> spread;
  std::vector<cv::Point2f> spread_previous;
  for (std::size_t i : order) {
    const cv::Point pixel(std::clamp(cvRound(kept[i].uv.x), 0, width - 1),
                          std::clamp(cvRound(kept[i].uv.y), 0, height - 1));
    if (mask.at<unsigned char>(pixel) == 0) {
      ++stats.rejected_spread;
      continue;
    }
    cv::circle(mask, pixel, radius, cv::Scalar(0), cv::FILLED);
    spread.push_back(kept[i]);
    spread_previous.push_back(previous_uv[i]);
  }
  // No new corner within border_px of the edge (KLT's window would leave the image).
  const int border = std::max(0, std::min({o.border_px, width / 2 - 1, height / 2 - 1}));
  if (border > 0) {
    mask.rowRange(0, border).setTo(0);
    mask.rowRange(height - border, height).setTo(0);
    mask.colRange(0, border).setTo(0);
    mask.colRange(width - border, width).setTo(0);
  }
  stats.tracked = static_cast<int>(spread.size());

  // Velocities of the continued tracks, before new ones join.
  FeatureFrame out;
  out.stamp = image.stamp;
  out.width = width;
  out.height = height;
  out.features.reserve(static_cast<std::size_t>(o.max_features));
  for (std::size_t i = 0; i < spread.size(); ++i) {
    Feature feature;
    feature.id = spread[i].id;
    feature.uv = Eigen::Vector2d(spread[i].uv.x, spread[i].uv.y);
    if (dt > 0.0) {
      feature.velocity_px = Eigen::Vector2d(spread[i].uv.x - spread_previous[i].x, spread[i].uv.y - spread_previous[i].y) / dt;
    }
    out.features.push_back(feature);
  }

  // 4. New corners outside the mask.
  const int wanted = o.max_features - static_cast<int>(spread.size());
  if (wanted > 0) {
    const std::vector<cv::Point2f> corners = detectCorners(gray, mask, wanted, o.quality_level, o.min_distance_px);
    for (const cv::Point2f& c : corners) {
      if (!s.camera.undistort({c.x, c.y})) continue;  // outside the lens model: the estimator cannot use it
      TrackPoint t;
      t.id = s.next_id++;
      t.uv = c;
      spread.push_back(t);
      Feature feature;
      feature.id = t.id;
      feature.uv = Eigen::Vector2d(c.x, c.y);
      out.features.push_back(feature);
      ++stats.detected;
    }
  }

  s.tracks.swap(spread);
  s.pyramid.swap(pyramid);
  s.last_stamp = image.stamp;
  s.stats = stats;
  return out;
}

}  // namespace vilog::camera
