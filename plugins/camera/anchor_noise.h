#pragma once
#include <Eigen/Core>

namespace vilog::camera {

/// The whitening of a reprojection residual (ReprojectionFactor) that counts the anchor's pixel
/// noise as well as the observer's.
///
/// An inverse-depth feature holds its anchor's measured ray ū_i fixed; only λ is estimated. The
/// noise of ū_i therefore reaches every residual of the feature: moved by δ, the point predicted
/// in keyframe j moves by G_n δ, G_n = ∂π/∂P_cj · R_cj_ci · [I₂; 0] / λ, and
/// e = S_j (π(P_cj) − ū_j) has the covariance I + G Gᵀ, G = S_j G_n S_i⁻¹ (S_k = J_k / σ, the
/// pixel whitening at ū_k: the anchor's noise is σ per pixel axis too). Whitened by S_j alone, a
/// clean residual's D is about twice a χ²(2) over the short baselines of a window, and the test
/// at 0.99 (9.21) rejected 12–16 % of the clean observations instead of 1 %.
///
/// The geometry is taken at its short-baseline limit, R_cj_ci = I and Z_j = Z_i, where
/// G_n = I and G = S_j S_i⁻¹ (the two pixels' lens Jacobians; G = I for a pinhole). The full G
/// was tried and is not used: it grows as the camera nears a feature (Z_i / Z_j: up to 100× here),
/// and the factors of one feature share the anchor's error, so inflating each by it on its own
/// throws away what their differences measure precisely (the parallax that carries the scale):
/// urban VI 120 s drifted 4.0 / 1.7 / 9.8 % (seeds 1–3) with it, against 0.9 / 1.4 / 1.8 % with S_j
/// alone. Returns S' = L⁻¹ S_j, L Lᵀ = I + G Gᵀ; S_j unchanged for a non-finite or singular input.
Eigen::Matrix2d whiteningWithAnchorNoise(const Eigen::Matrix2d& S_i, const Eigen::Matrix2d& S_j);

}  // namespace vilog::camera
