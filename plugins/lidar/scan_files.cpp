#include "scan_files.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace vilog::lidar {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

struct PcdField {
  std::string name;
  int size = 4;
  char type = 'F';
  int count = 1;
  int offset = 0;  // bytes from the start of a point (binary) or column index (ascii)
};

double readValue(const char* p, const PcdField& f) {
  switch (f.type) {
    case 'F':
      if (f.size == 4) { float v; std::memcpy(&v, p, 4); return v; }
      if (f.size == 8) { double v; std::memcpy(&v, p, 8); return v; }
      break;
    case 'U':
      if (f.size == 1) return static_cast<std::uint8_t>(*p);
      if (f.size == 2) { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
      if (f.size == 4) { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
      break;
    case 'I':
      if (f.size == 1) return static_cast<std::int8_t>(*p);
      if (f.size == 2) { std::int16_t v; std::memcpy(&v, p, 2); return v; }
      if (f.size == 4) { std::int32_t v; std::memcpy(&v, p, 4); return v; }
      break;
  }
  return std::nan("");
}

}  // namespace

PointCloud readKittiBin(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) fail(path, "cannot open");
  const std::streamsize bytes = in.tellg();
  if (bytes % 16 != 0) fail(path, "size " + std::to_string(bytes) + " is not a multiple of 16 (x y z r float32)");
  in.seekg(0);
  std::vector<float> raw(static_cast<std::size_t>(bytes / 4));
  if (!in.read(reinterpret_cast<char*>(raw.data()), bytes)) fail(path, "short read");
  PointCloud cloud;
  cloud.points.reserve(raw.size() / 4);
  for (std::size_t i = 0; i + 3 < raw.size(); i += 4) {
    LidarPoint p;
    p.x = raw[i];
    p.y = raw[i + 1];
    p.z = raw[i + 2];
    p.intensity = raw[i + 3];
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) cloud.points.push_back(p);
  }
  return cloud;
}

PointCloud readPcd(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open");
  std::vector<PcdField> fields;
  std::size_t points = 0;
  std::string data;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "FIELDS") {
      std::string name;
      while (ls >> name) fields.push_back(PcdField{name});
    } else if (key == "SIZE" || key == "TYPE" || key == "COUNT") {
      for (auto& f : fields) {
        std::string v;
        if (!(ls >> v)) fail(path, "header line '" + line + "' has fewer entries than FIELDS");
        if (key == "SIZE") f.size = std::stoi(v);
        if (key == "TYPE") f.type = v.at(0);
        if (key == "COUNT") f.count = std::stoi(v);
      }
    } else if (key == "POINTS") {
      ls >> points;
    } else if (key == "DATA") {
      ls >> data;
      break;
    }
  }
  if (data.empty()) fail(path, "no DATA line in the header");
  if (data != "ascii" && data != "binary") fail(path, "DATA " + data + " is not supported (ascii, binary)");
  int stride = 0;
  int column = 0;
  const PcdField* fx = nullptr;
  const PcdField* fy = nullptr;
  const PcdField* fz = nullptr;
  const PcdField* fi = nullptr;
  const PcdField* fr = nullptr;
  const PcdField* ft = nullptr;
  for (auto& f : fields) {
    f.offset = data == "binary" ? stride : column;
    stride += f.size * f.count;
    column += f.count;
  }
  for (const auto& f : fields) {
    if (f.name == "x") fx = &f;
    if (f.name == "y") fy = &f;
    if (f.name == "z") fz = &f;
    if (f.name == "intensity") fi = &f;
    if (f.name == "ring") fr = &f;
    if (f.name == "time" || f.name == "t") ft = &f;
  }
  if (!fx || !fy || !fz) fail(path, "FIELDS lack x, y or z");
  PointCloud cloud;
  cloud.points.reserve(points);
  auto add = [&](auto&& value) {
    LidarPoint p;
    p.x = static_cast<float>(value(*fx));
    p.y = static_cast<float>(value(*fy));
    p.z = static_cast<float>(value(*fz));
    if (fi) p.intensity = static_cast<float>(value(*fi));
    if (fr) p.ring = static_cast<std::uint16_t>(value(*fr));
    if (ft) p.time_offset_s = static_cast<float>(value(*ft));
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) cloud.points.push_back(p);
  };
  if (data == "binary") {
    std::vector<char> buffer(points * static_cast<std::size_t>(stride));
    if (!in.read(buffer.data(), static_cast<std::streamsize>(buffer.size())))
      fail(path, "binary data shorter than POINTS " + std::to_string(points) + " × " +
                     std::to_string(stride) + " bytes");
    for (std::size_t i = 0; i < points; ++i) {
      const char* base = buffer.data() + i * static_cast<std::size_t>(stride);
      add([&](const PcdField& f) { return readValue(base + f.offset, f); });
    }
  } else {
    std::vector<double> values(static_cast<std::size_t>(column));
    for (std::size_t i = 0; i < points; ++i) {
      for (auto& v : values)
        if (!(in >> v)) fail(path, "ascii data ends at point " + std::to_string(i));
      add([&](const PcdField& f) { return values[static_cast<std::size_t>(f.offset)]; });
    }
  }
  return cloud;
}

}  // namespace vilog::lidar
