#pragma once
#include <Eigen/Core>

#include "sensor_setup.h"

namespace vilog::sim {

/// Projects a point in the camera frame (z forward) through the pinhole + radial-tangential
/// (k1 k2 p1 p2 k3, OpenCV's order) model into distorted pixels. False behind the camera or
/// outside the region where the distortion polynomial is monotonic (normalised r² > 1.3).
bool projectRadtan(const CameraSetup& c, const Eigen::Vector3d& p_c, Eigen::Vector2d& uv);

/// The inverse of projectRadtan's distortion: the undistorted normalised coordinates (x, y) of
/// the ray through distorted pixel uv (Newton's method on the distortion polynomial, from the
/// distorted point). False when it does not converge to 1e-12 in the normalised plane, or
/// converges where the polynomial folds (its Jacobian not orientation-preserving, or the radial
/// factor ≤ 0: the point mirrored through the centre) or beyond r² = 10
/// (72° off the axis): a pixel no ray of the model reaches. It reaches beyond projectRadtan's
/// r² ≤ 1.3 where the model is still monotonic (the corners of EuRoC's cam0): an image shows
/// the whole field of view, but the feature mode (and the image truth) has no landmark there.
bool unprojectRadtan(const CameraSetup& c, const Eigen::Vector2d& uv, Eigen::Vector2d& xy);

}  // namespace vilog::sim
