#include "image_renderer.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include "camera_model.h"
#include "random_stream.h"

namespace vilog::sim {
namespace {

constexpr double kMaxRayM = 500.0;
constexpr double kPatternContrast = 0.6;

double albedo(SurfaceKind kind) {
  switch (kind) {
    case SurfaceKind::kGround: return 0.42;
    case SurfaceKind::kBuilding: return 0.55;
    case SurfaceKind::kPole: return 0.5;
    case SurfaceKind::kTrunk: return 0.36;
    case SurfaceKind::kCrown: return 0.32;
    default: return 0.5;
  }
}

// The smooth base of a surface: albedo, sun, low-frequency variation of the hit point.
double baseShade(SurfaceKind kind, const Eigen::Vector3d& n, const Eigen::Vector3d& p) {
  // A fixed sun along (0.3, 0.5, 0.81) / 0.99805 (no static object: plugins keep no globals).
  const double n_dot_sun = (0.3 * n.x() + 0.5 * n.y() + 0.81 * n.z()) / 0.9980480950335009;
  const double lambert = 0.7 + 0.3 * std::max(0.0, n_dot_sun);
  const double tau = 2.0 * M_PI;
  const double wave = (std::sin(tau * (0.8 * p.x() + 0.6 * p.y()) / 1.7) +
                       std::sin(tau * (-0.6 * p.x() + 0.5 * p.y() + 0.62 * p.z()) / 2.9) +
                       std::sin(tau * (0.3 * p.x() - 0.7 * p.y() + 0.65 * p.z()) / 4.3)) / 3.0;
  return albedo(kind) * lambert * (1.0 + 0.08 * wave);
}

double skyShade(const Eigen::Vector3d& d_w) { return 0.78 + 0.12 * std::max(0.0, d_w.z()); }

// A counter-based normal stream for one row: SplitMix64 over a per-row seed (Box–Muller pairs).
class RowNoise {
 public:
  RowNoise(std::uint64_t seed, std::uint64_t frame, std::uint64_t row)
      : state_(splitMix64(seed ^ splitMix64(frame ^ splitMix64(row + 0x5851F42D4C957F2DULL)))) {}
  double next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform(), u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }

 private:
  double uniform() {
    state_ += 0x9E3779B97F4A7C15ULL;
    return static_cast<double>(splitMix64(state_) >> 11) * (1.0 / 9007199254740992.0);
  }
  std::uint64_t state_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace

ImageRenderer::ImageRenderer(const CameraSetup& setup, const World& world, const RayCaster& caster,
                             const LandmarkPatches& patches)
    : setup_(setup), world_(world), caster_(caster), patches_(patches) {
  const int W = setup_.width, H = setup_.height;
  corner_xy_.resize(static_cast<size_t>(W + 1) * (H + 1));
  corner_valid_.resize(corner_xy_.size());
  for (int j = 0; j <= H; ++j) {
    for (int i = 0; i <= W; ++i) {
      const size_t k = static_cast<size_t>(j) * (W + 1) + i;
      Eigen::Vector2d xy;
      corner_valid_[k] = unprojectRadtan(setup_, Eigen::Vector2d(i - 0.5, j - 0.5), xy) ? 1 : 0;
      corner_xy_[k] = corner_valid_[k] ? xy : Eigen::Vector2d::Zero();
    }
  }
}

bool ImageRenderer::pixelValid(int i, int j) const {
  const size_t W1 = static_cast<size_t>(setup_.width) + 1, k = static_cast<size_t>(j) * W1 + i;
  return corner_valid_[k] && corner_valid_[k + 1] && corner_valid_[k + W1] && corner_valid_[k + W1 + 1];
}

Eigen::Vector2d ImageRenderer::rayAt(int i, int j, double su, double sv) const {
  const size_t W1 = static_cast<size_t>(setup_.width) + 1, k = static_cast<size_t>(j) * W1 + i;
  return (1 - sv) * ((1 - su) * corner_xy_[k] + su * corner_xy_[k + 1]) +
         sv * ((1 - su) * corner_xy_[k + W1] + su * corner_xy_[k + W1 + 1]);
}

double ImageRenderer::intensity(const Pose& T_w_c, int u, int v) const {
  if (u < 0 || v < 0 || u >= setup_.width || v >= setup_.height) return 0.0;
  return shade(T_w_c.q.toRotationMatrix(), T_w_c.p, u, v);
}

double ImageRenderer::shade(const Eigen::Matrix3d& R_w_c, const Eigen::Vector3d& o, int i, int j) const {
  if (!pixelValid(i, j)) return 0.0;
  const Eigen::Vector2d xy = rayAt(i, j, 0.5, 0.5);
  const Eigen::Vector3d d = R_w_c * Eigen::Vector3d(xy.x(), xy.y(), 1.0).normalized();
  RayHit hit;
  if (!caster_.cast(o, d, kMaxRayM, hit)) return skyShade(d);
  const Eigen::Vector3d p = o + hit.t * d;
  const double base = baseShade(hit.kind, hit.normal, p);
  const std::int64_t lm = patches_.find(p, hit.normal);
  if (lm < 0) return base;
  // Box filter of the corner pattern over the pixel: the decal on the patch's tangent plane.
  const LandmarkPatch& patch = patches_.patch(static_cast<std::uint32_t>(lm));
  const Eigen::Vector3d n_c = R_w_c.transpose() * patch.n_w, e1_c = R_w_c.transpose() * patch.e1_w,
                        e2_c = R_w_c.transpose() * patch.e2_w, l_c = R_w_c.transpose() * (patch.p_w - o);
  const double n_dot_l = n_c.dot(l_c);
  // (a, b) on the tangent plane of the ray at (su, sv) inside the pixel; false when parallel.
  auto planeAt = [&](double su, double sv, double& a, double& b) {
    const Eigen::Vector2d s = rayAt(i, j, su, sv);
    const Eigen::Vector3d r(s.x(), s.y(), 1.0);
    const double den = n_c.dot(r);
    if (std::fabs(den) < 1e-12) return false;
    const Eigen::Vector3d q = (n_dot_l / den) * r - l_c;
    a = q.dot(e1_c);
    b = q.dot(e2_c);
    return true;
  };
  // The ray-to-plane map is projective, so the lines a = 0 and b = 0 cross the pixel only if
  // its corners' a (or b) differ in sign: a pixel without an edge takes the smooth pattern at
  // its centre; only edge pixels are box-filtered.
  int a_pos = 0, b_pos = 0, corners = 0;
  for (int c = 0; c < 4; ++c) {
    double a, b;
    if (!planeAt(c & 1, c >> 1, a, b)) continue;
    a_pos += a >= 0.0;
    b_pos += b >= 0.0;
    ++corners;
  }
  if (corners == 4 && (a_pos == 0 || a_pos == 4) && (b_pos == 0 || b_pos == 4)) {
    double a, b;
    planeAt(0.5, 0.5, a, b);
    return base * (1.0 + kPatternContrast * cornerPattern(a, b, patch.radius_m));
  }
  const int n = std::max(1, setup_.supersampling);
  double sum = 0.0;
  for (int sj = 0; sj < n; ++sj) {
    for (int si = 0; si < n; ++si) {
      double a, b;
      if (planeAt((si + 0.5) / n, (sj + 0.5) / n, a, b)) sum += cornerPattern(a, b, patch.radius_m);
    }
  }
  return base * (1.0 + kPatternContrast * sum / (n * n));
}

void ImageRenderer::renderRows(const Pose& T_w_c, int row0, int row_step, double gain, double noise_sigma,
                               std::uint64_t noise_seed, std::uint64_t frame, Image& image) const {
  const Eigen::Matrix3d R_w_c = T_w_c.q.toRotationMatrix();
  for (int j = row0; j < setup_.height; j += row_step) {
    RowNoise noise(noise_seed, frame, static_cast<std::uint64_t>(j));
    std::uint8_t* row = image.data.data() + static_cast<size_t>(j) * image.step;
    for (int i = 0; i < setup_.width; ++i) {
      double v = 255.0 * gain * shade(R_w_c, T_w_c.p, i, j);
      if (noise_sigma > 0.0) v += noise_sigma * noise.next();
      row[i] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
    }
  }
}

Image ImageRenderer::render(const Pose& T_w_c, Timestamp stamp, double gain, double noise_sigma,
                            std::uint64_t noise_seed, std::uint64_t frame) const {
  Image image;
  image.stamp = stamp;
  image.width = setup_.width;
  image.height = setup_.height;
  image.channels = 1;
  image.step = setup_.width;
  image.data.assign(static_cast<size_t>(image.step) * image.height, 0);
  const int threads = std::clamp(setup_.render_threads, 1, 64);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) {
    pool.emplace_back([&, t] { renderRows(T_w_c, t, threads, gain, noise_sigma, noise_seed, frame, image); });
  }
  renderRows(T_w_c, 0, threads, gain, noise_sigma, noise_seed, frame, image);
  for (auto& th : pool) th.join();
  return image;
}

}  // namespace vilog::sim
