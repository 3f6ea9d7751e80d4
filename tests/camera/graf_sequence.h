#pragma once
// The test sequence of the camera tracker: graf1.png (../shared/data/images, grey) warped by 30
// homographies from the identity to H13 (H1to3p.xml), the true flow known at every pixel.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "camera_model.h"
#include "vilog/measurements/image.h"

namespace vilog::camera::testing {

/// ../shared/data/images/<name> as 8-bit grey (IMREAD_GRAYSCALE); fails the test when missing.
cv::Mat loadGray(const std::string& name);

/// H13 of H1to3p.xml (x3 ~ H13 x1), normalised to H(2,2) = 1.
cv::Matx33d loadH13();

/// H(s) = (1 − s) I + s H13 (both with H(2,2) = 1): the identity at s = 0, H13 at s = 1, and
/// a homography in between (det > 0 along the path for this H13, checked by the caller).
cv::Matx33d interpolate(const cv::Matx33d& H13, double s);

/// `steps` + 1 homographies H_k = interpolate(H13, k / steps), optionally conjugated by a
/// scaling S (H_k → S H_k S⁻¹: the same warp on an image resized by S).
std::vector<cv::Matx33d> grafPath(int steps, double scale_u = 1.0, double scale_v = 1.0);

/// dst(x) = src(H⁻¹ x): pixel x of src goes to H x; outside the source, black.
cv::Mat warp(const cv::Mat& src, const cv::Matx33d& H, cv::Size size);

/// H applied to a pixel.
cv::Point2d apply(const cv::Matx33d& H, const cv::Point2d& x);

/// An Image (mono) of a grey cv::Mat at `stamp` (its rows packed, step = width).
Image toImage(const cv::Mat& gray, Timestamp stamp);

/// A distortion-free pinhole camera of the image's size, focal `f` px, centred.
CameraModel pinholeCamera(int width, int height, double f);

}  // namespace vilog::camera::testing
