#include "vilog/dataset/format.h"

#include <filesystem>
#include <fstream>
#include <set>

#include "number_text.h"
#include "vilog/errors.h"

namespace vilog::dataset {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFormatName = "vilog-dataset";

/// "<file>:<line>: <message>" (yaml-cpp lines are 0-based; a node without a mark gives no line).
[[noreturn]] void fail(const std::string& file, const YAML::Node& node,
                       const std::string& message) {
  std::string where = file;
  if (node.IsDefined() && node.Mark().line >= 0) {
    where += ":" + std::to_string(node.Mark().line + 1);
  }
  throw InputError(where + ": " + message);
}

const YAML::Node require(const std::string& file, const YAML::Node& map, const char* key,
                         const std::string& path) {
  const YAML::Node value = map[key];
  if (!value.IsDefined()) fail(file, map, "missing key '" + path + key + "'");
  return value;
}

void rejectUnknownKeys(const std::string& file, const YAML::Node& map,
                       const std::set<std::string>& known, const std::string& path) {
  for (const auto& entry : map) {
    const std::string key = entry.first.Scalar();
    if (known.count(key) == 0) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      fail(file, entry.first, "unknown key '" + path + key + "' (expected one of: " + list + ")");
    }
  }
}

std::string scalarOf(const std::string& file, const YAML::Node& node, const std::string& key,
                     const char* expected) {
  if (!node.IsScalar()) fail(file, node, "'" + key + "' must be " + expected);
  return node.Scalar();
}

template <class Int>
Int integerOf(const std::string& file, const YAML::Node& node, const std::string& key,
              const char* expected) {
  const std::string text = scalarOf(file, node, key, expected);
  Int value{};
  if (!detail::parseInt(text, value)) {
    fail(file, node, "'" + key + "' must be " + expected + ", got '" + text + "'");
  }
  return value;
}

/// A file name inside the folder: relative, without "..", not empty.
std::string relativeFileOf(const std::string& file, const YAML::Node& node,
                           const std::string& key) {
  const std::string name = scalarOf(file, node, key, "a file name");
  const fs::path p(name);
  bool escapes = name.empty() || p.is_absolute();
  for (const auto& part : p) escapes = escapes || part == "..";
  if (escapes) {
    fail(file, node, "'" + key + "' must be a file inside the folder, got '" + name + "'");
  }
  return name;
}

StreamInfo readStream(const std::string& file, const YAML::Node& node, std::size_t index) {
  const std::string path = "sensors[" + std::to_string(index) + "].";
  if (!node.IsMap()) fail(file, node, "'" + path.substr(0, path.size() - 1) + "' must be a map");
  rejectUnknownKeys(file, node,
                    {"name", "kind", "payload", "file", "count", "first_stamp_ns",
                     "last_stamp_ns"},
                    path);
  StreamInfo info;
  info.name = scalarOf(file, require(file, node, "name", path), path + "name", "a sensor name");
  if (info.name.empty()) fail(file, node["name"], "'" + path + "name' is empty");

  const YAML::Node kind_node = require(file, node, "kind", path);
  const std::string kind = scalarOf(file, kind_node, path + "kind", "a sensor kind");
  const auto parsed_kind = parseSensorKind(kind);
  if (!parsed_kind) {
    fail(file, kind_node, "sensor '" + info.name + "': unknown kind '" + kind +
                              "' (expected imu, camera, lidar or gnss)");
  }
  info.kind = *parsed_kind;

  const YAML::Node payload_node = require(file, node, "payload", path);
  const std::string payload = scalarOf(file, payload_node, path + "payload", "a payload");
  const auto parsed_payload = parseStreamPayload(payload);
  if (!parsed_payload) {
    fail(file, payload_node, "sensor '" + info.name + "': unknown payload '" + payload +
                                 "' (expected imu, features, images, point_clouds or gnss)");
  }
  info.payload = *parsed_payload;
  if (!payloadFitsKind(info.payload, info.kind)) {
    fail(file, payload_node, "sensor '" + info.name + "': payload '" + payload +
                                 "' does not fit kind '" + kind + "'");
  }

  info.file = relativeFileOf(file, require(file, node, "file", path), path + "file");
  info.count = integerOf<std::uint64_t>(file, require(file, node, "count", path), path + "count",
                                        "a non-negative integer");
  const YAML::Node first = require(file, node, "first_stamp_ns", path);
  const YAML::Node last = require(file, node, "last_stamp_ns", path);
  if (info.count == 0) {
    // An empty stream has no stamps: null (or 0) is accepted.
    if (!first.IsNull()) {
      info.first_stamp = integerOf<Timestamp>(file, first, path + "first_stamp_ns", "null or ns");
    }
    if (!last.IsNull()) {
      info.last_stamp = integerOf<Timestamp>(file, last, path + "last_stamp_ns", "null or ns");
    }
  } else {
    info.first_stamp = integerOf<Timestamp>(file, first, path + "first_stamp_ns",
                                            "an integer stamp in ns");
    info.last_stamp = integerOf<Timestamp>(file, last, path + "last_stamp_ns",
                                           "an integer stamp in ns");
    if (info.last_stamp < info.first_stamp) {
      fail(file, last, "sensor '" + info.name + "': last_stamp_ns " +
                           std::to_string(info.last_stamp) + " is before first_stamp_ns " +
                           std::to_string(info.first_stamp));
    }
  }
  return info;
}

}  // namespace

const char* toString(SensorKind kind) {
  switch (kind) {
    case SensorKind::kImu: return "imu";
    case SensorKind::kCamera: return "camera";
    case SensorKind::kLidar: return "lidar";
    case SensorKind::kGnss: return "gnss";
  }
  return "unknown";
}

std::optional<SensorKind> parseSensorKind(const std::string& text) {
  for (SensorKind kind :
       {SensorKind::kImu, SensorKind::kCamera, SensorKind::kLidar, SensorKind::kGnss}) {
    if (text == toString(kind)) return kind;
  }
  return std::nullopt;
}

const char* toString(StreamPayload payload) {
  switch (payload) {
    case StreamPayload::kImu: return "imu";
    case StreamPayload::kFeatures: return "features";
    case StreamPayload::kImages: return "images";
    case StreamPayload::kPointClouds: return "point_clouds";
    case StreamPayload::kGnss: return "gnss";
  }
  return "unknown";
}

std::optional<StreamPayload> parseStreamPayload(const std::string& text) {
  for (StreamPayload payload : {StreamPayload::kImu, StreamPayload::kFeatures,
                                StreamPayload::kImages, StreamPayload::kPointClouds,
                                StreamPayload::kGnss}) {
    if (text == toString(payload)) return payload;
  }
  return std::nullopt;
}

bool payloadFitsKind(StreamPayload payload, SensorKind kind) {
  switch (kind) {
    case SensorKind::kImu: return payload == StreamPayload::kImu;
    case SensorKind::kCamera:
      return payload == StreamPayload::kFeatures || payload == StreamPayload::kImages;
    case SensorKind::kLidar: return payload == StreamPayload::kPointClouds;
    case SensorKind::kGnss: return payload == StreamPayload::kGnss;
  }
  return false;
}

DatasetIndex readIndex(const std::string& directory) {
  std::error_code ec;
  if (!fs::exists(directory, ec)) {
    throw InputError(directory + ": no such data-set folder");
  }
  if (!fs::is_directory(directory, ec)) {
    throw InputError(directory + ": is not a folder (expected a data-set folder with " +
                     kIndexFileName + ")");
  }
  const std::string file = (fs::path(directory) / kIndexFileName).string();
  if (!fs::exists(file, ec)) {
    throw InputError(file + ": missing: " + directory +
                     " is not a vilog data-set folder (or its writer did not finish)");
  }
  YAML::Node loaded;
  try {
    loaded = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw InputError(file + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  // Only const access below: yaml-cpp's non-const operator[] would insert missing keys.
  const YAML::Node& root = loaded;
  if (!root.IsMap()) fail(file, root, "expected a map with format, version and sensors");
  rejectUnknownKeys(file, root, {"format", "version", "sensors", "ground_truth", "metadata"}, "");

  const YAML::Node format = require(file, root, "format", "");
  if (!format.IsScalar() || format.Scalar() != kFormatName) {
    fail(file, format, std::string("'format' must be '") + kFormatName + "'");
  }
  DatasetIndex index;
  const YAML::Node version = require(file, root, "version", "");
  std::int64_t v = 0;
  if (!version.IsScalar() || !detail::parseInt(version.Scalar(), v)) {
    fail(file, version, "'version' must be an integer");
  }
  if (v != kFormatVersion) {
    fail(file, version, "data-set format version " + std::to_string(v) +
                            " is not supported (this vilog reads version " +
                            std::to_string(kFormatVersion) + ")");
  }
  index.version = static_cast<int>(v);

  const YAML::Node sensors = require(file, root, "sensors", "");
  if (!sensors.IsSequence()) fail(file, sensors, "'sensors' must be a list");
  std::set<std::string> names;
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    StreamInfo info = readStream(file, sensors[i], i);
    if (!names.insert(info.name).second) {
      fail(file, sensors[i], "sensor '" + info.name + "' is listed twice");
    }
    index.sensors.push_back(std::move(info));
  }

  const YAML::Node truth = root["ground_truth"];
  if (truth.IsDefined() && !truth.IsNull()) {
    if (!truth.IsMap()) fail(file, truth, "'ground_truth' must be null or a map {file, count}");
    rejectUnknownKeys(file, truth, {"file", "count"}, "ground_truth.");
    index.has_ground_truth = true;
    index.ground_truth_file =
        relativeFileOf(file, require(file, truth, "file", "ground_truth."), "ground_truth.file");
    index.ground_truth_count = integerOf<std::uint64_t>(
        file, require(file, truth, "count", "ground_truth."), "ground_truth.count",
        "a non-negative integer");
  }
  const YAML::Node metadata = root["metadata"];
  if (metadata.IsDefined()) index.metadata = YAML::Clone(metadata);
  return index;
}

void writeIndex(const std::string& directory, const DatasetIndex& index) {
  YAML::Emitter out;
  out << YAML::Comment("vilog data set; format: docs/dataset_format.md");
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << kFormatName;
  out << YAML::Key << "version" << YAML::Value << index.version;
  out << YAML::Key << "sensors" << YAML::Value << YAML::BeginSeq;
  for (const StreamInfo& s : index.sensors) {
    out << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << s.name;
    out << YAML::Key << "kind" << YAML::Value << toString(s.kind);
    out << YAML::Key << "payload" << YAML::Value << toString(s.payload);
    out << YAML::Key << "file" << YAML::Value << s.file;
    out << YAML::Key << "count" << YAML::Value << static_cast<unsigned long long>(s.count);
    out << YAML::Key << "first_stamp_ns" << YAML::Value;
    if (s.count == 0) {
      out << YAML::Null;
    } else {
      out << static_cast<long long>(s.first_stamp);
    }
    out << YAML::Key << "last_stamp_ns" << YAML::Value;
    if (s.count == 0) {
      out << YAML::Null;
    } else {
      out << static_cast<long long>(s.last_stamp);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "ground_truth" << YAML::Value;
  if (index.has_ground_truth) {
    out << YAML::BeginMap;
    out << YAML::Key << "file" << YAML::Value << index.ground_truth_file;
    out << YAML::Key << "count" << YAML::Value
        << static_cast<unsigned long long>(index.ground_truth_count);
    out << YAML::EndMap;
  } else {
    out << YAML::Null;
  }
  if (index.metadata.IsDefined() && !index.metadata.IsNull()) {
    out << YAML::Key << "metadata" << YAML::Value << index.metadata;
  }
  out << YAML::EndMap;
  if (!out.good()) {
    throw InputError(directory + "/" + kIndexFileName + ": cannot emit: " + out.GetLastError());
  }

  const fs::path final_path = fs::path(directory) / kIndexFileName;
  const fs::path temp_path = fs::path(directory) / (std::string(kIndexFileName) + ".tmp");
  {
    std::ofstream file(temp_path, std::ios::binary | std::ios::trunc);
    file << out.c_str() << '\n';
    file.close();
    if (!file) throw InputError(temp_path.string() + ": cannot write the data-set index");
  }
  std::error_code ec;
  fs::rename(temp_path, final_path, ec);
  if (ec) {
    throw InputError(final_path.string() + ": cannot write the data-set index: " + ec.message());
  }
}

}  // namespace vilog::dataset
