#pragma once
#include "vilog/pose.h"
#include "vilog/time.h"

namespace vilog {

/// A ground-truth pose T_w_b of the body (IMU) frame in the world frame, at the IMU clock.
/// Only the evaluation sees it: it never reaches the estimator.
struct GroundTruthPose {
  Timestamp stamp = 0;
  Pose T_w_b;
};

}  // namespace vilog
