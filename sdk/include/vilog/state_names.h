#pragma once
#include <string>

#include "vilog/ids.h"

/// Typed state names (DESIGN.md, state registry). Every optimised quantity is a named block:
///   nav/<kf>/pose            kPose  [p_w_b, q_w_b]
///   nav/<kf>/speed_bias      9-vector [v_w (3), b_a (3), b_g (3)]
///   calib/<sensor>/extrinsic kPose  T_b_s = [p_b_s, q_b_s]
///   calib/<sensor>/dt        1-vector, s (t_true = t_stamp + dt)
///   calib/<sensor>/dt/<kf>   a per-keyframe offset, linked by a random-walk prior
///   feat/<cam>/<id>          1-vector inverse depth λ = 1/Z (1/m) of the point in the camera
///                            frame of its anchor keyframe (Z along the optical axis), anchored
///                            there; <id> the track id
namespace vilog::state_names {

inline std::string navPose(KeyframeId kf) { return "nav/" + std::to_string(kf) + "/pose"; }
inline std::string navSpeedBias(KeyframeId kf) {
  return "nav/" + std::to_string(kf) + "/speed_bias";
}
inline std::string extrinsic(const std::string& sensor) { return "calib/" + sensor + "/extrinsic"; }
inline std::string timeOffset(const std::string& sensor) { return "calib/" + sensor + "/dt"; }
inline std::string timeOffsetAt(const std::string& sensor, KeyframeId kf) {
  return "calib/" + sensor + "/dt/" + std::to_string(kf);
}
inline std::string feature(const std::string& camera, std::uint64_t id) {
  return "feat/" + camera + "/" + std::to_string(id);
}

/// Sizes of the navigation blocks.
inline constexpr int kPoseSize = 7;
inline constexpr int kSpeedBiasSize = 9;

}  // namespace vilog::state_names
