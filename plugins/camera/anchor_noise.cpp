#include "anchor_noise.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace vilog::camera {

Eigen::Matrix2d whiteningWithAnchorNoise(const Eigen::Matrix2d& S_i, const Eigen::Matrix2d& S_j) {
  if (!S_i.allFinite() || !S_j.allFinite()) return S_j;
  const Eigen::FullPivLU<Eigen::Matrix2d> lu_i(S_i);
  if (!lu_i.isInvertible()) return S_j;
  const Eigen::Matrix2d G = S_j * lu_i.inverse();
  const Eigen::LLT<Eigen::Matrix2d> llt(Eigen::Matrix2d::Identity() + G * G.transpose());
  if (llt.info() != Eigen::Success) return S_j;
  const Eigen::Matrix2d out = llt.matrixL().solve(S_j);
  return out.allFinite() ? out : S_j;
}

}  // namespace vilog::camera
