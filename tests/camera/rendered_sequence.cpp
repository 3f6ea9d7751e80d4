#include "rendered_sequence.h"

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include <yaml-cpp/yaml.h>

#include "sensor_setup.h"
#include "sim_source.h"

namespace vilog::camera::testing {

PinholeRadtan eurocCam0() {
  PinholeRadtan K;
  K.fx = 458.654, K.fy = 457.296, K.cx = 367.215, K.cy = 248.375;
  K.k1 = -0.28340811, K.k2 = 0.07395907, K.p1 = 0.00019359, K.p2 = 1.76187114e-05, K.k3 = 0.0;
  K.width = 752, K.height = 480;
  return K;
}

PinholeRadtan i2navCamera() {
  const sim::CameraSetup s;  // the simulator's default camera
  PinholeRadtan K;
  K.fx = s.fx, K.fy = s.fy, K.cx = s.cx, K.cy = s.cy;
  K.k1 = s.k1, K.k2 = s.k2, K.p1 = s.p1, K.p2 = s.p2, K.k3 = s.k3;
  K.width = s.width, K.height = s.height;
  return K;
}

namespace {

std::string intrinsicsYaml(const PinholeRadtan& K) {
  std::ostringstream out;
  out << std::setprecision(17) << "intrinsics: {fx: " << K.fx << ", fy: " << K.fy << ", cx: " << K.cx
      << ", cy: " << K.cy << ", width: " << K.width << ", height: " << K.height << ", distortion: [" << K.k1
      << ", " << K.k2 << ", " << K.p1 << ", " << K.p2 << ", " << K.k3 << "]}";
  return out.str();
}

std::map<Timestamp, std::vector<LandmarkTruth>> readTruth(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": not written");
  std::map<Timestamp, std::vector<LandmarkTruth>> truth;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#' || line.rfind("stamp_ns", 0) == 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (cells.size() != 9) {
      throw std::runtime_error(file.string() + ":" + std::to_string(number) + ": 9 columns expected, got " +
                               std::to_string(cells.size()));
    }
    LandmarkTruth row;
    row.landmark = static_cast<std::uint32_t>(std::stoul(cells[1]));
    row.uv = {std::stod(cells[2]), std::stod(cells[3])};
    row.depth_m = std::stod(cells[4]);
    row.flow_px = {std::stod(cells[5]), std::stod(cells[6])};
    truth[static_cast<Timestamp>(std::stoll(cells[0]))].push_back(row);
  }
  return truth;
}

}  // namespace

RenderedSequence renderSequence(const std::string& sim_params, const PinholeRadtan& K, std::size_t frames,
                                const std::string& cam0_extra) {
  YAML::Node params = YAML::Load(sim_params);
  params["truth"]["cam0"] = YAML::Load("{" + intrinsicsYaml(K) + (cam0_extra.empty() ? "" : ", " + cam0_extra) + "}");
  sim::SimSource source;
  source.configure(params, PluginContext{"source", "source", "", nullptr});
  SourceContext context;
  context.sensors.push_back(SensorRequest{"cam0", "camera", "", YAML::Node()});
  source.open(context);

  const auto dir = std::filesystem::temp_directory_path() / ("vilog_rendered_sequence_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  source.writeExtras(dir.string());
  RenderedSequence sequence;
  sequence.truth = readTruth(dir / "cam0_image_truth.csv");
  std::filesystem::remove_all(dir);

  Measurement m;
  while (sequence.frames.size() < frames && source.next(m)) {
    if (const auto* image = std::get_if<Image>(&m.data)) sequence.frames.push_back(*image);
  }
  sequence.camera = radtanCamera(K);
  return sequence;
}

}  // namespace vilog::camera::testing
