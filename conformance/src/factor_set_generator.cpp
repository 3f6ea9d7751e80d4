#include "vilog/conformance/factor_set_generator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "vilog/time.h"

namespace vilog::conformance {
namespace {

constexpr Timestamp kFirstStamp = 1'700'000'000'000'000'000;  // a Unix-epoch-like clock
constexpr Timestamp kSecond = 1'000'000'000;

// Draws from distributions written here, not std::*_distribution, whose algorithms differ
// between standard libraries: the windows are the same on every platform.
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  int integer(int lo, int hi) {  // [lo, hi]
    return lo + static_cast<int>(engine_() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  bool chance(double p) { return uniform() < p; }
  double normal() {  // Box–Muller
    const double u1 = std::max(uniform(), 1e-300);
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  double chiSquare(int dim) {
    double sum = 0.0;
    for (int i = 0; i < dim; ++i) {
      const double z = normal();
      sum += z * z;
    }
    return sum;
  }
  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace

std::vector<GeneratedWindow> generateFactorWindows(std::uint64_t seed,
                                                   const FactorSetOptions& options) {
  Draw draw(seed);
  std::vector<GeneratedWindow> windows;
  for (int w = 0; w < options.windows; ++w) {
    GeneratedWindow window;
    const int keyframes = draw.integer(3, 12);
    const KeyframeId first_kf = static_cast<KeyframeId>(w) * 10;
    FactorId next_id = static_cast<FactorId>(w) * 100000 + 1 + draw.integer(0, 50);
    auto add = [&](Modality m, const char* sensor, KeyframeId kf, int dim, double d2) {
      FactorResidual f;
      f.id = next_id;
      next_id += 1 + static_cast<FactorId>(draw.integer(0, 3));
      f.modality = m;
      f.sensor = sensor;
      f.keyframe = kf;
      f.stamp = kFirstStamp + kf * kSecond;
      f.dim = dim;
      f.d2 = d2;
      window.factors.push_back(f);
    };
    // A frame's tallies as the kernel gives them: N^all = its factors here plus those culled in
    // earlier windows (sometimes some were).
    auto tally = [&](std::size_t first, int removed_before) {
      const int n = static_cast<int>(window.factors.size() - first);
      for (std::size_t i = first; i < window.factors.size(); ++i) {
        window.factors[i].frame_all = n + removed_before;
        window.factors[i].frame_removed = removed_before;
      }
    };
    auto residual = [&](int dim, bool bad_group) {
      double d2 = draw.chiSquare(dim);
      const double rate = bad_group ? 0.8 : options.outlier_rate;
      if (draw.chance(rate)) d2 *= 10.0 + 190.0 * draw.uniform();
      return d2;
    };
    for (int k = 0; k < keyframes; ++k) {
      const KeyframeId kf = first_kf + k;
      if (k == 0 && draw.chance(0.8)) add(modality::kPrior, "kernel", kf, 15, residual(15, false));
      if (k > 0) add(modality::kImu, "imu0", kf, 15, residual(15, false));
      // Two cameras: two frames of modality V on one keyframe.
      for (const char* camera : {"cam0", "cam1"}) {
        const bool bad_v = draw.chance(options.bad_frame_rate);
        const std::size_t first = window.factors.size();
        for (int i = draw.integer(0, 25); i > 0; --i) {
          add(modality::kVisual, camera, kf, 2, residual(2, bad_v));
        }
        tally(first, draw.chance(0.3) ? draw.integer(0, 6) : 0);
      }
      const bool bad_l = draw.chance(options.bad_frame_rate);
      const std::size_t first_l = window.factors.size();
      for (int i = draw.integer(0, 40); i > 0; --i) {
        add(modality::kLidar, "lidar0", kf, 1, residual(1, bad_l));
      }
      tally(first_l, draw.chance(0.3) ? draw.integer(0, 10) : 0);
      if (draw.chance(0.7)) {
        add(modality::kGnss, "gnss0", kf, 3, residual(3, false));
        tally(window.factors.size() - 1, 0);
      }
    }
    window.window.index = w;
    window.window.oldest = kFirstStamp + first_kf * kSecond;
    window.window.newest = kFirstStamp + (first_kf + keyframes - 1) * kSecond;
    windows.push_back(std::move(window));
  }
  return windows;
}

std::vector<GeneratedWindow> withNonFiniteResiduals(std::vector<GeneratedWindow> windows,
                                                    std::uint64_t seed) {
  Draw draw(seed ^ 0x9e3779b97f4a7c15ull);
  const double values[] = {std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()};
  for (GeneratedWindow& window : windows) {
    for (FactorResidual& f : window.factors) {
      if (draw.chance(0.2)) f.d2 = values[draw.integer(0, 2)];
    }
  }
  return windows;
}

GeneratedWindow shuffled(GeneratedWindow window, std::uint64_t seed) {
  Draw draw(seed ^ 0x5851f42d4c957f2dull);
  // Fisher–Yates with the engine directly (std::shuffle's use of it is library-specific).
  auto& factors = window.factors;
  for (std::size_t i = factors.size(); i > 1; --i) {
    const std::size_t j = static_cast<std::size_t>(draw.engine()() % i);
    std::swap(factors[i - 1], factors[j]);
  }
  return window;
}

}  // namespace vilog::conformance
