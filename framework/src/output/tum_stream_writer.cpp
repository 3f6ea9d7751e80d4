#include "output/tum_stream_writer.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "eval/trajectory.h"

namespace vilog::kernel {
namespace {

// Beyond this magnitude "%.9f" needs more digits than a double has: not a pose but divergence.
constexpr double kMaxPositionM = 1e15;

std::string describe(const KeyframeEstimate& keyframe) {
  return "keyframe " + std::to_string(keyframe.id) + " at t = " + formatSeconds(keyframe.stamp) +
         " s";
}

}  // namespace

TumStreamWriter::TumStreamWriter(const std::string& path) : file_(path) {}

void TumStreamWriter::write(const KeyframeEstimate& keyframe) {
  const Pose& T_w_b = keyframe.T_w_b;
  if (!T_w_b.p.allFinite() || !T_w_b.q.coeffs().allFinite()) {
    throw std::runtime_error("refusing to write a non-finite pose to '" + path() + "': " +
                             describe(keyframe));
  }
  if (T_w_b.p.cwiseAbs().maxCoeff() > kMaxPositionM) {
    throw std::runtime_error("refusing to write a position beyond 1e15 m to '" + path() +
                             "': " + describe(keyframe));
  }
  const double norm = T_w_b.q.norm();
  if (!(norm > 1e-9)) {
    throw std::runtime_error("refusing to write a zero quaternion to '" + path() + "': " +
                             describe(keyframe));
  }
  if (lines_ > 0 && keyframe.stamp < last_stamp_) {
    throw std::runtime_error("refusing to write poses out of time order to '" + path() + "': " +
                             describe(keyframe) + " comes after t = " +
                             formatSeconds(last_stamp_) + " s");
  }
  eval::StampedPose pose;
  pose.t = keyframe.stamp;
  pose.T_w_b = Pose(T_w_b.p, T_w_b.q.normalized());
  std::ostringstream line;
  eval::writeTumTrajectory(eval::Trajectory{pose}, line);
  file_.append(line.str());
  last_stamp_ = keyframe.stamp;
  ++lines_;
}

}  // namespace vilog::kernel
