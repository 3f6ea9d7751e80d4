// Tests of the simulator's image mode (source.camera.output: images): the rendered corners lie
// where the feature mode projects the landmarks (OpenCV's Shi-Tomasi detector and cornerSubPix,
// independent of the renderer), the clock convention, darkness, determinism, the truth file,
// the folder round trip, and source.start_s.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <array>
#include <iostream>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "camera_generator.h"
#include "camera_model.h"
#include "image_generator.h"
#include "sim_source.h"
#include "vilog/dataset/folder_reader.h"
#include "vilog/dataset/folder_writer.h"
#include "vilog/errors.h"

namespace vilog::sim {
namespace {

using Sensors = std::vector<std::pair<std::string, std::string>>;

std::unique_ptr<SimSource> makeSource(const std::string& params_yaml, const Sensors& sensors) {
  auto source = std::make_unique<SimSource>();
  source->configure(YAML::Load(params_yaml), PluginContext{"source", "source", "", nullptr});
  SourceContext context;
  for (const auto& [name, plugin] : sensors) context.sensors.push_back(SensorRequest{name, plugin, "", YAML::Node()});
  source->open(context);
  return source;
}

// EuRoC cam0 (752 × 480, f ≈ 458 px) and the i2Nav-Robot camera (1600 × 1200, the default).
const char* kEurocIntrinsics =
    "intrinsics: {fx: 458.654, fy: 457.296, cx: 367.215, cy: 248.375, width: 752, height: 480, "
    "distortion: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]}";

struct CornerScore {
  size_t checked = 0, within = 0;
  std::vector<double> errors;
};

// Detects corners in the image (Shi-Tomasi, then cornerSubPix) and, for every landmark the
// frame shows whose corner patch spans at least `min_patch_px` pixels in radius along its
// foreshortened axis (R · f / depth · |cos| of the view angle on the surface: a road marking
// 40 m ahead seen from 1.5 m up is a few pixels thin, no detector's corner), the distance from
// the nearest detection to the landmark's projection. The search knows nothing of the
// projections: they are only compared with what it found.
void scoreFrame(const Image& image, const std::vector<LandmarkView>& truth, const LandmarkPatches& patches, double f_px,
                double min_patch_px, const Eigen::Vector3d& p_w_c, std::map<int, CornerScore>& by_range) {
  const cv::Mat img(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.data.data()), image.step);
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(img, corners, 5000, 0.01, 4.0, cv::noArray(), 5);
  ASSERT_FALSE(corners.empty());
  cv::cornerSubPix(img, corners, cv::Size(4, 4), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 1e-3));
  for (const LandmarkView& v : truth) {
    const LandmarkPatch& patch = patches.patch(v.landmark);
    const double cos_view = std::fabs(patch.n_w.dot((patch.p_w - p_w_c).normalized()));
    if (patch.radius_m * f_px / v.depth_m * cos_view < min_patch_px) continue;
    const int bin = v.depth_m < 8.0 ? 0 : v.depth_m < 20.0 ? 1 : 2;
    CornerScore& s = by_range[bin];
    double best = 1e9;
    for (const auto& c : corners) best = std::min(best, std::hypot(c.x - v.uv.x(), c.y - v.uv.y()));
    ++s.checked;
    s.errors.push_back(best);
    if (best <= 0.5) ++s.within;
  }
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// Renders `frames` frames from `params` (noise off) and scores every frame's corners.
std::map<int, CornerScore> scoreScenario(const std::string& params, double f_px) {
  auto source = makeSource(params, {{"cam0", "camera"}});
  auto* gen = dynamic_cast<ImageGenerator*>(source->generator(0));
  EXPECT_NE(gen, nullptr);
  if (gen == nullptr) return {};
  gen->setKeepTruth(true);
  const LandmarkPatches patches(source->scenario().world);
  std::map<int, CornerScore> by_range;
  Measurement m;
  CameraSetup setup;  // the default T_b_c: what the truth of these scenarios keeps
  while (source->next(m)) {
    const Eigen::Vector3d p_w_c = (source->scenario().trajectory.poseAt(gen->lastSceneTime()) * setup.T_b_c).p;
    scoreFrame(std::get<Image>(m.data), gen->lastTruth(), patches, f_px, 5.0, p_w_c, by_range);
  }
  return by_range;
}

void expectCornersOnProjections(const std::map<int, CornerScore>& by_range, const std::string& what) {
  const char* names[] = {"< 8 m", "8-20 m", ">= 20 m"};
  size_t checked = 0;
  for (const auto& [bin, s] : by_range) {
    const double share = static_cast<double>(s.within) / static_cast<double>(s.checked);
    std::cout << what << " range " << names[bin] << ": " << s.within << " / " << s.checked
              << " within 0.5 px, median " << median(s.errors) << " px\n";
    checked += s.checked;
    if (s.checked < 10) continue;
    EXPECT_GE(share, 0.8) << what << ", range " << names[bin];
    EXPECT_LT(median(s.errors), 0.25) << what << ", range " << names[bin];
  }
  EXPECT_GE(checked, 60u) << what;
  EXPECT_GE(by_range.size(), 2u) << what << ": corners at more than one range";
}

TEST(SimImages, RenderedCornersLieOnFeatureModeProjectionsEuroc) {
  // Urban while driving (t 40 s) and the MAV in flight (a 12 s flight lands after its end):
  // facades, poles, trees and the ground.
  expectCornersOnProjections(
      scoreScenario(std::string("{scenario: urban, duration_s: 41, start_s: 40, noise: false, camera: {output: images}, "
                                "truth: {cam0: {dt_s: 0.015, ") + kEurocIntrinsics + "}}}",
                    458.0),
      "urban 752x480");
  expectCornersOnProjections(
      scoreScenario(std::string("{scenario: mav, duration_s: 12, start_s: 11.5, noise: false, camera: {output: images}, "
                                "truth: {cam0: {dt_s: 0.015, ") + kEurocIntrinsics + "}}}",
                    458.0),
      "mav 752x480");
}

// With the exposure noise on (σ 2 grey levels, the default) and the trigger jitter (the truth
// follows each frame's scene time), the corners stay where the feature mode projects them.
TEST(SimImages, RenderedCornersWithExposureNoise) {
  expectCornersOnProjections(
      scoreScenario(std::string("{scenario: urban, duration_s: 41, start_s: 40, camera: {output: images}, "
                                "truth: {cam0: {dt_s: 0.015, ") + kEurocIntrinsics + "}}}",
                    458.0),
      "urban 752x480 with noise");
}

TEST(SimImages, RenderedCornersLieOnFeatureModeProjectionsI2nav) {
  expectCornersOnProjections(
      scoreScenario("{scenario: urban, duration_s: 40.2, start_s: 40, noise: false, camera: {output: images}, "
                    "truth: {cam0: {dt_s: 0.015}}}",
                    1065.0),
      "urban 1600x1200");
}

TEST(SimImages, FrameShowsTheSceneAtStampPlusTimeOffset) {
  // With dt = 50 ms in flight, the corners sit at the projection at t_stamp + dt, not at
  // t_stamp: the detections are scored against both.
  auto source = makeSource(std::string("{scenario: mav, duration_s: 12, start_s: 11.7, noise: false, "
                                       "camera: {output: images}, truth: {cam0: {dt_s: 0.05, ") +
                               kEurocIntrinsics + "}}}",
                           {{"cam0", "camera"}});
  auto* gen = dynamic_cast<ImageGenerator*>(source->generator(0));
  ASSERT_NE(gen, nullptr);
  gen->setKeepTruth(true);
  const LandmarkPatches patches(source->scenario().world);
  std::map<int, CornerScore> at_dt, at_stamp;
  Measurement m;
  CameraSetup setup;
  setup.fx = 458.654, setup.fy = 457.296, setup.cx = 367.215, setup.cy = 248.375;
  setup.k1 = -0.28340811, setup.k2 = 0.07395907, setup.p1 = 0.00019359, setup.p2 = 1.76187114e-05, setup.k3 = 0;
  size_t moved = 0;
  while (source->next(m)) {
    const Image& image = std::get<Image>(m.data);
    const double t_stamp = toSeconds(image.stamp) - 1700000000.0;
    EXPECT_NEAR(gen->lastSceneTime(), t_stamp + 0.05, 1e-6);
    std::vector<LandmarkView> shifted = gen->lastTruth();
    const Pose T_c_w = (source->scenario().trajectory.poseAt(t_stamp) * setup.T_b_c).inverse();
    for (auto& v : shifted) {
      Eigen::Vector2d uv;
      ASSERT_TRUE(projectRadtan(setup, T_c_w * source->scenario().world.landmarks[v.landmark].p_w, uv));
      if ((uv - v.uv).norm() > 1.0) ++moved;
      v.uv = uv;
    }
    const Eigen::Vector3d p_w_c = (source->scenario().trajectory.poseAt(gen->lastSceneTime()) * setup.T_b_c).p;
    scoreFrame(image, gen->lastTruth(), patches, 458.0, 5.0, p_w_c, at_dt);
    scoreFrame(image, shifted, patches, 458.0, 5.0, p_w_c, at_stamp);
  }
  size_t n = 0, within_dt = 0, within_stamp = 0;
  for (const auto& [bin, s] : at_dt) n += s.checked, within_dt += s.within;
  for (const auto& [bin, s] : at_stamp) within_stamp += s.within;
  ASSERT_GT(n, 20u);
  EXPECT_GT(moved, n / 2) << "the test needs image motion over 50 ms";
  EXPECT_GE(within_dt, 8 * n / 10);
  EXPECT_LT(within_stamp, within_dt / 2);
}

struct ImageStats {
  double mean = 0, stddev = 0;
};

ImageStats stats(const Image& image) {
  double s = 0, s2 = 0;
  for (std::uint8_t v : image.data) s += v, s2 += static_cast<double>(v) * v;
  const double n = static_cast<double>(image.data.size());
  return {s / n, std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)))};
}

const char* kSmallCamera =
    "intrinsics: {fx: 120, fy: 120, cx: 79.5, cy: 59.5, width: 160, height: 120, distortion: [-0.2, 0.05, 0.001, -0.001]}";

TEST(SimImages, DarknessGivesDarkNoisyFramesAndLossNoFrame) {
  auto source = makeSource(std::string("{scenario: urban, duration_s: 3, camera: {output: images, darkness: [[1.0, 1.5]], "
                                       "loss: [[2.0, 2.25]]}, truth: {cam0: {") + kSmallCamera + "}}}",
                           {{"cam0", "camera"}});
  Measurement m;
  std::vector<ImageStats> lit, dark;
  size_t frames = 0;
  while (source->next(m)) {
    const Image& image = std::get<Image>(m.data);
    ASSERT_EQ(image.data.size(), 160u * 120u);
    const double t = toSeconds(image.stamp) - 1700000000.0;
    EXPECT_FALSE(t > 2.0 - 1e-6 && t < 2.25 + 1e-6) << "a frame in the loss interval at " << t;
    (t >= 1.0 - 1e-6 && t <= 1.5 + 1e-6 ? dark : lit).push_back(stats(image));
    ++frames;
  }
  EXPECT_EQ(frames, 31u - 3u);
  ASSERT_EQ(dark.size(), 6u);
  for (const auto& d : dark) {
    EXPECT_LT(d.mean, 0.1 * lit.front().mean);
    EXPECT_GT(d.stddev, 2.0);  // noisy, not black
  }
}

TEST(SimImages, SameImageForAnyThreadCountAndNoNoiseWithNoiseOff) {
  auto render = [](const std::string& more) {
    auto source = makeSource(std::string("{scenario: mav, duration_s: 20.1, start_s: 20.0, ") + more + ", truth: {cam0: {" +
                                 kSmallCamera + "}}}",
                             {{"cam0", "camera"}});
    Measurement m;
    EXPECT_TRUE(source->next(m));
    return std::get<Image>(m.data).data;
  };
  const auto one = render("camera: {output: images, render_threads: 1}");
  const auto two = render("camera: {output: images, render_threads: 3}");
  EXPECT_EQ(one, two);
  const auto clean = render("noise: false, camera: {output: images}");
  const auto clean2 = render("noise: false, camera: {output: images, exposure_noise: 30}");
  EXPECT_EQ(clean, clean2) << "noise: false turns the exposure noise off";
  double diff2 = 0;
  for (size_t i = 0; i < one.size(); ++i) diff2 += (double(one[i]) - clean[i]) * (double(one[i]) - clean[i]);
  const double sigma = std::sqrt(diff2 / one.size());
  EXPECT_NEAR(sigma, 2.0, 0.3) << "the default exposure noise is 2 grey levels";
}

// The renderer's rays: unprojectRadtan inverts projectRadtan and reaches every pixel of both
// cameras; past a model's fold it refuses.
TEST(SimCameraModel, UnprojectInvertsProjectOverTheImage) {
  CameraSetup i2nav;
  CameraSetup euroc;
  euroc.width = 752, euroc.height = 480;
  euroc.fx = 458.654, euroc.fy = 457.296, euroc.cx = 367.215, euroc.cy = 248.375;
  euroc.k1 = -0.28340811, euroc.k2 = 0.07395907, euroc.p1 = 0.00019359, euroc.p2 = 1.76187114e-05, euroc.k3 = 0;
  for (const CameraSetup& c : {i2nav, euroc}) {
    size_t ok = 0, total = 0, compared = 0;
    double worst = 0.0;
    for (double v = -0.5; v <= c.height - 0.5; v += 7.3) {
      for (double u = -0.5; u <= c.width - 0.5; u += 7.3) {
        ++total;
        Eigen::Vector2d xy, uv;
        if (!unprojectRadtan(c, Eigen::Vector2d(u, v), xy)) continue;
        ++ok;
        if (xy.squaredNorm() > 1.3) continue;  // beyond projectRadtan's limit (EuRoC's corners)
        ASSERT_TRUE(projectRadtan(c, Eigen::Vector3d(xy.x(), xy.y(), 1.0), uv));
        worst = std::max(worst, (uv - Eigen::Vector2d(u, v)).norm());
        ++compared;
      }
    }
    EXPECT_LT(worst, 1e-8) << c.width;  // the Newton tolerance, 1e-12 normalised, × f
    EXPECT_GT(compared, total / 2) << c.width;
    // Both models are monotonic over their images: every pixel has its ray (no black corners).
    EXPECT_EQ(ok, total) << c.width;
  }
  // A strongly barrel model folds at r² = 2/3 (r_d at most 0.544): beyond, a pixel has no ray.
  CameraSetup fold;
  fold.k1 = -0.5, fold.k2 = fold.p1 = fold.p2 = fold.k3 = 0.0;
  Eigen::Vector2d xy;
  EXPECT_TRUE(unprojectRadtan(fold, Eigen::Vector2d(fold.cx + 0.3 * fold.fx, fold.cy), xy));
  EXPECT_FALSE(unprojectRadtan(fold, Eigen::Vector2d(fold.cx + 0.6 * fold.fx, fold.cy), xy));
}

// source.truth.<name>.output sets one camera's mode over source.camera.output.
TEST(SimImages, OneCameraRendersTheOtherTracks) {
  auto source = makeSource(std::string("{scenario: urban, duration_s: 1, camera: {output: features}, truth: {cam1: {output: images, ") +
                               kSmallCamera + "}}}",
                           {{"cam0", "camera"}, {"cam1", "camera"}});
  Measurement m;
  size_t features = 0, images = 0;
  while (source->next(m)) {
    if (m.sensor == "cam0") features += std::holds_alternative<FeatureFrame>(m.data);
    if (m.sensor == "cam1") images += std::holds_alternative<Image>(m.data);
  }
  EXPECT_EQ(features, 11u);
  EXPECT_EQ(images, 11u);
}

TEST(SimImages, UnknownOutputIsAConfigError) {
  try {
    makeSource("{scenario: urban, duration_s: 2, camera: {output: pictures}}", {{"cam0", "camera"}});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("source.camera.output"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pictures"), std::string::npos) << e.what();
  }
  try {
    makeSource("{scenario: urban, duration_s: 2, truth: {cam0: {output: video}}}", {{"cam0", "camera"}});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("source.truth.cam0.output"), std::string::npos) << e.what();
  }
  EXPECT_THROW(makeSource("{scenario: urban, duration_s: 2, truth: {lidar0: {output: images}}}", {{"lidar0", "lidar"}}),
               ConfigError);
}

// The truth file beside the data: one row per landmark a frame shows; a landmark in two
// consecutive frames moves by the flow written in the first; the feature mode's features are
// rows of it, at their pixels and velocities.
TEST(SimImages, TruthFileFlowAgreesWithTheNextFramesProjection) {
  const auto dir = std::filesystem::temp_directory_path() / "vilog_sim_images_truth";
  std::filesystem::remove_all(dir);
  auto source = makeSource(std::string("{scenario: urban, duration_s: 41, start_s: 40, noise: false, camera: {output: images}, "
                                       "truth: {cam0: {") + kEurocIntrinsics + "}}}",
                           {{"cam0", "camera"}});
  source->writeExtras(dir.string());  // before any frame is read: from the schedule, nothing rendered
  std::ifstream in(dir / "cam0_image_truth.csv");
  ASSERT_TRUE(in);
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line[0], '#');
  std::getline(in, line);
  EXPECT_EQ(line, "stamp_ns,landmark,u_px,v_px,depth_m,flow_u_px,flow_v_px,velocity_u_px_s,velocity_v_px_s");
  std::map<std::pair<long long, long long>, std::array<double, 7>> rows;
  std::set<long long> stamps;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<std::string> cells;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 9u) << line;
    std::array<double, 7> v;
    for (int i = 0; i < 7; ++i) v[i] = std::stod(cells[i + 2]);
    rows[{std::stoll(cells[0]), std::stoll(cells[1])}] = v;
    stamps.insert(std::stoll(cells[0]));
  }
  EXPECT_EQ(stamps.size(), 11u);  // 40.0 .. 41.0 s
  EXPECT_GE(*stamps.begin(), 1700000040000000000LL);
  size_t pairs = 0;
  for (const auto& [key, v] : rows) {
    auto next = rows.find({key.first + 100000000LL, key.second});
    if (next == rows.end()) continue;
    EXPECT_NEAR(next->second[0] - v[0], v[3], 1e-6);
    EXPECT_NEAR(next->second[1] - v[1], v[4], 1e-6);
    EXPECT_GT(v[2], 0.5);
    ++pairs;
  }
  EXPECT_GT(pairs, 100u);
  // Every feature of the feature mode on the same config is a row, at the same pixel and with
  // the same velocity (noise off: no tracker faults, no velocity noise).
  auto features = makeSource(std::string("{scenario: urban, duration_s: 41, start_s: 40, noise: false, "
                                         "truth: {cam0: {") + kEurocIntrinsics + "}}}",
                             {{"cam0", "camera"}});
  auto* gen = dynamic_cast<CameraGenerator*>(features->generator(0));
  ASSERT_NE(gen, nullptr);
  Measurement m;
  size_t matched = 0;
  while (features->next(m)) {
    const auto& f = std::get<FeatureFrame>(m.data);
    for (size_t i = 0; i < f.features.size(); ++i) {
      auto row = rows.find({f.stamp, gen->lastLandmarkIds()[i]});
      ASSERT_NE(row, rows.end()) << "landmark " << gen->lastLandmarkIds()[i] << " at " << f.stamp;
      EXPECT_NEAR(row->second[0], f.features[i].uv.x(), 1e-6);
      EXPECT_NEAR(row->second[1], f.features[i].uv.y(), 1e-6);
      EXPECT_NEAR(row->second[5], f.features[i].velocity_px.x(), 1e-6);
      EXPECT_NEAR(row->second[6], f.features[i].velocity_px.y(), 1e-6);
      ++matched;
    }
  }
  EXPECT_GT(matched, 500u);
  std::filesystem::remove_all(dir);
}

// Images go through the folder format and come back byte for byte.
TEST(SimImages, FolderRoundTripKeepsEveryByte) {
  const auto dir = std::filesystem::temp_directory_path() / "vilog_sim_images_folder";
  std::filesystem::remove_all(dir);
  auto source = makeSource(std::string("{scenario: mav, duration_s: 21, start_s: 20, camera: {output: images}, truth: {cam0: {") +
                               kSmallCamera + "}}}",
                           {{"imu0", "imu"}, {"cam0", "camera"}});
  std::vector<Measurement> written;
  dataset::FolderWriter writer;
  writer.open(dir.string(), {{"imu0", dataset::SensorKind::kImu}, {"cam0", dataset::SensorKind::kCamera}});
  Measurement m;
  while (source->next(m)) {
    writer.write(m);
    written.push_back(m);
  }
  writer.close();
  ASSERT_TRUE(std::filesystem::exists(dir / "cam0.images.bin"));
  dataset::FolderReader reader;
  reader.open(dir.string());
  ASSERT_NE(reader.findSensor("cam0"), nullptr);
  EXPECT_EQ(reader.findSensor("cam0")->payload, dataset::StreamPayload::kImages);
  size_t i = 0, images = 0;
  while (reader.next(m)) {
    ASSERT_LT(i, written.size());
    EXPECT_EQ(m.sensor, written[i].sensor);
    EXPECT_EQ(stampOf(m.data), stampOf(written[i].data));
    if (const auto* a = std::get_if<Image>(&m.data)) {
      const auto& b = std::get<Image>(written[i].data);
      EXPECT_EQ(a->width, b.width);
      EXPECT_EQ(a->height, b.height);
      EXPECT_EQ(a->step, b.step);
      EXPECT_EQ(a->data, b.data);
      ++images;
    }
    ++i;
  }
  EXPECT_EQ(i, written.size());
  EXPECT_EQ(images, 11u);
  std::filesystem::remove_all(dir);
}

// source.start_s cuts the data: what remains is the run without it from there on, in both
// camera modes; the ground truth and the time span start there too.
TEST(SimSource, StartSkipsAheadAndKeepsTheRestOfTheData) {
  const std::string base = "{scenario: urban, duration_s: 8, seed: 4";
  const Sensors sensors = {{"imu0", "imu"}, {"cam0", "camera"}, {"lidar0", "lidar"}, {"gnss0", "gnss"}};
  auto full = makeSource(base + "}", sensors);
  auto cut = makeSource(base + ", start_s: 5}", sensors);
  const Timestamp begin = fromSeconds(1700000005.0);
  std::vector<Measurement> tail, got;
  Measurement m;
  while (full->next(m)) {
    if (stampOf(m.data) >= begin) tail.push_back(m);
  }
  while (cut->next(m)) got.push_back(m);
  ASSERT_EQ(got.size(), tail.size());
  for (size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].sensor, tail[i].sensor);
    ASSERT_EQ(stampOf(got[i].data), stampOf(tail[i].data));
    if (const auto* f = std::get_if<FeatureFrame>(&got[i].data)) {
      const auto& g = std::get<FeatureFrame>(tail[i].data);
      ASSERT_EQ(f->features.size(), g.features.size());
      for (size_t k = 0; k < f->features.size(); ++k) {
        EXPECT_EQ(f->features[k].id, g.features[k].id);
        EXPECT_EQ(f->features[k].uv, g.features[k].uv);
      }
    }
    if (const auto* s = std::get_if<ImuSample>(&got[i].data)) {
      EXPECT_EQ(s->accel_b, std::get<ImuSample>(tail[i].data).accel_b);
    }
  }
  EXPECT_GE(stampOf(got.front().data), begin);
  EXPECT_EQ(cut->timeSpan()->first, begin);
  EXPECT_EQ(cut->groundTruth().front().stamp, begin);
  EXPECT_EQ(full->groundTruth().back().stamp, cut->groundTruth().back().stamp);
  // Images: the first frame is the one at start_s.
  auto images = makeSource(std::string("{scenario: urban, duration_s: 8, start_s: 5, camera: {output: images}, truth: {cam0: {") +
                               kSmallCamera + "}}}",
                           {{"cam0", "camera"}});
  ASSERT_TRUE(images->next(m));
  EXPECT_EQ(stampOf(m.data), begin);
  EXPECT_THROW(makeSource(base + ", start_s: 8}", sensors), ConfigError);
}

}  // namespace
}  // namespace vilog::sim
