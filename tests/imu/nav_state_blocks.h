#pragma once
// A keyframe's nav blocks written into a kernel state registry, for the IMU tests that need a
// registry (the benchmark does not link the kernel, so this is apart from imu_test_util.h).
#include <algorithm>
#include <string>

#include "preintegration.h"
#include "state/state_registry.h"
#include "vilog/state_names.h"

namespace vilog::imu::testing {

/// Writes a keyframe's nav blocks (`nav/<k>/pose`, `nav/<k>/speed_bias`) at `s`, creating them
/// as the kernel does (owner "kernel", anchored at k) when they do not exist yet.
inline void putState(kernel::StateRegistryImpl& registry, KeyframeId k, const NavState& s) {
  double pose[7] = {s.p_w_b.x(), s.p_w_b.y(), s.p_w_b.z(), s.q_w_b.x(),
                    s.q_w_b.y(), s.q_w_b.z(), s.q_w_b.w()};
  double sb[9];
  for (int k = 0; k < 3; ++k) {
    sb[k] = s.v_w[k];
    sb[3 + k] = s.bias_accel[k];
    sb[6 + k] = s.bias_gyro[k];
  }
  const std::string pn = state_names::navPose(k), sn = state_names::navSpeedBias(k);
  if (registry.contains(pn)) {
    std::copy(pose, pose + 7, registry.find(pn));
    std::copy(sb, sb + 9, registry.find(sn));
  } else {
    registry.create(pn, ManifoldKind::kPose, 0, pose, "kernel", k);
    registry.create(sn, ManifoldKind::kEuclidean, 9, sb, "kernel", k);
  }
}

}  // namespace vilog::imu::testing
