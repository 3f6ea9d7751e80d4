// VI on rendered images end to end (issue 13; label `long`: the images take ~0.5 s of CPU a
// frame to render): `mav` VI 60 s with the simulator's 1600×1200 rendered frames tracked by the
// camera plugin's OpenCV front end, against the same seed's feature frames. Required: ATE ≤ 1.5×
// the feature-frame run's and ≤ 0.3 m.
#include <cmath>
#include <iostream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "run_util.h"

namespace {

using namespace vilog::e2e;  // NOLINT: test-local helpers

// ATE (m) from a run's summary.json; NaN when the run failed or wrote none.
double ateOfRun(const std::string& name, const std::string& sets, std::string* log) {
  const fs::path root = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const int status = runVilog("run " + std::string(VILOG_SOURCE_DIR) + "/configs/sim/mav_vi.yaml " + sets +
                                  " --out " + root.string(),
                              log);
  std::string summary;
  for (const std::string& line : readLines(root / "summary.json")) summary += line;
  fs::remove_all(root);
  const std::size_t key = summary.find("\"ate_m\": ");
  if (status != 0 || key == std::string::npos) return std::nan("");
  return std::stod(summary.substr(key + 9));
}

TEST(CameraImages, ViOnRenderedImagesIsAsAccurateAsOnFeatureFrames) {
  std::string log_features, log_images;
  const double ate_features = ateOfRun("vilog_vi_features", "--set source.duration_s=60", &log_features);
  const double ate_images =
      ateOfRun("vilog_vi_images", "--set source.duration_s=60 --set source.camera.output=images", &log_images);
  ASSERT_TRUE(std::isfinite(ate_features)) << log_features;
  ASSERT_TRUE(std::isfinite(ate_images)) << log_images;
  std::cout << "[ camera images ] ATE on images " << ate_images << " m, on feature frames " << ate_features
            << " m\n";
  EXPECT_LE(ate_images, 1.5 * ate_features);
  EXPECT_LE(ate_images, 0.3);
}

}  // namespace
