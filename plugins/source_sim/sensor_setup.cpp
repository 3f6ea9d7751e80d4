#include "sensor_setup.h"

namespace vilog::sim {

Pose defaultTbc() {
  Eigen::Matrix4d T;
  T << 0.00549192, -0.00206914, 0.99998278, 0.09,  //
      0.99998051, -0.00295932, -0.00549803, -0.2,  //
      0.00297065, 0.99999348, 0.00205284, -0.054,  //
      0, 0, 0, 1;
  return Pose::fromMatrix(T);
}

Pose defaultTbl() {
  Eigen::Matrix4d T;
  T << 0.99993817, -0.00770257, -0.00802099, 0.042,  //
      -0.0077132, -0.99996941, -0.00129509, -0.018,  //
      -0.00801077, 0.00135687, -0.99996699, -0.063,  //
      0, 0, 0, 1;
  return Pose::fromMatrix(T);
}

Eigen::Vector3d defaultLeverArm() { return Eigen::Vector3d(0.0, -0.07, -0.365); }

}  // namespace vilog::sim
