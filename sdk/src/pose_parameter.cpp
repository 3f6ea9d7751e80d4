#include "vilog/pose_parameter.h"

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "vilog/errors.h"

namespace vilog {
namespace {

// A look-up that does not insert (yaml-cpp 0.7's non-const operator[] does).
YAML::Node child(const YAML::Node& node, const std::string& key) {
  const YAML::Node& c = node;
  const YAML::Node v = c[key];
  return (v && !v.IsNull()) ? v : YAML::Node(YAML::NodeType::Undefined);
}

std::vector<double> numbers(const YAML::Node& node, const std::string& path, const char* what) {
  try {
    return node.as<std::vector<double>>();
  } catch (const YAML::Exception&) {
    throw ConfigError(path, what);
  }
}

Pose fromMatrixNode(const YAML::Node& m, const std::string& path) {
  const char* what = "4 rows of 4 numbers or 16 numbers";
  std::vector<double> flat;
  if (m.IsSequence() && m.size() == 4 && m[0].IsSequence()) {
    for (std::size_t r = 0; r < 4; ++r) {
      const std::vector<double> row = numbers(m[r], path, what);
      if (row.size() != 4) throw ConfigError(path, what);
      flat.insert(flat.end(), row.begin(), row.end());
    }
  } else {
    flat = numbers(m, path, what);
  }
  if (flat.size() != 16) throw ConfigError(path, what);
  Eigen::Matrix4d T;
  for (int i = 0; i < 16; ++i) {
    if (!std::isfinite(flat[i])) throw ConfigError(path, "finite numbers");
    T(i / 4, i % 4) = flat[i];
  }
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-3 ||
      R.determinant() < 0.0) {
    throw ConfigError(path, "a rigid transform: its upper-left 3 x 3 is not a rotation");
  }
  if ((T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    throw ConfigError(path, "a rigid transform: its last row is not 0 0 0 1");
  }
  return Pose::fromMatrix(T);
}

}  // namespace

Pose readPoseParameter(const YAML::Node& node, const std::string& path) {
  if (!node || !node.IsMap()) {
    throw ConfigError(path, "{p: [x, y, z], q: [x, y, z, w]} or {matrix: 4x4}");
  }
  if (const YAML::Node m = child(node, "matrix")) return fromMatrixNode(m, path + ".matrix");
  std::vector<double> p{0, 0, 0};
  std::vector<double> q{0, 0, 0, 1};
  if (const YAML::Node n = child(node, "p")) p = numbers(n, path + ".p", "3 numbers");
  if (const YAML::Node n = child(node, "q")) q = numbers(n, path + ".q", "4 numbers x, y, z, w");
  if (p.size() != 3) throw ConfigError(path + ".p", "3 numbers");
  if (q.size() != 4) throw ConfigError(path + ".q", "4 numbers x, y, z, w");
  for (double v : p) {
    if (!std::isfinite(v)) throw ConfigError(path + ".p", "finite numbers");
  }
  const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
  if (!(std::fabs(quat.norm() - 1.0) < 1e-3)) throw ConfigError(path + ".q", "a unit quaternion");
  return Pose(Eigen::Vector3d(p[0], p[1], p[2]), quat.normalized());
}

}  // namespace vilog
