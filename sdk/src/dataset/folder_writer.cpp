#include "vilog/dataset/folder_writer.h"

#include <filesystem>
#include <set>
#include <stdexcept>

#include "stream_writer.h"
#include "vilog/dataset/ground_truth_file.h"
#include "vilog/errors.h"

namespace vilog::dataset {
namespace {

namespace fs = std::filesystem;

bool isSafeFileName(const std::string& name) {
  if (name.empty() || name.front() == '.') return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

}  // namespace

struct FolderWriter::Impl {
  std::string directory;
  std::vector<std::unique_ptr<detail::StreamWriter>> streams;
  bool open = false;
  bool has_ground_truth = false;
  std::uint64_t ground_truth_count = 0;
  YAML::Node metadata;
  // The stream of the previous write(): sources often yield runs of one sensor.
  std::size_t last = 0;

  detail::StreamWriter& streamOf(const Measurement& m) {
    if (last < streams.size() && streams[last]->name() == m.sensor) return *streams[last];
    for (std::size_t i = 0; i < streams.size(); ++i) {
      if (streams[i]->name() == m.sensor) {
        last = i;
        return *streams[i];
      }
    }
    std::string names;
    for (const auto& s : streams) names += (names.empty() ? "" : ", ") + s->name();
    throw InputError("data set '" + directory + "': measurement at stamp " +
                     std::to_string(stampOf(m.data)) + " ns for sensor '" + m.sensor +
                     "', which the data set was not opened with (it has: " + names + ")");
  }
};

FolderWriter::FolderWriter() : impl_(std::make_unique<Impl>()) {}
FolderWriter::~FolderWriter() = default;

void FolderWriter::open(const std::string& directory, const std::vector<SensorSpec>& sensors) {
  if (impl_->open) throw std::logic_error("FolderWriter::open: already open");
  std::set<std::string> names;
  for (const SensorSpec& s : sensors) {
    if (!isSafeFileName(s.name)) {
      throw InputError("data set '" + directory + "': sensor name '" + s.name +
                       "' cannot name a file (letters, digits, '_', '-', '.'; no leading '.')");
    }
    if (!names.insert(s.name).second) {
      throw InputError("data set '" + directory + "': sensor '" + s.name + "' given twice");
    }
  }
  std::error_code ec;
  if (fs::exists(directory, ec) && !fs::is_directory(directory, ec)) {
    throw InputError(directory + ": exists and is not a folder; cannot write a data set there");
  }
  fs::create_directories(directory, ec);
  if (ec) throw InputError(directory + ": cannot create the folder: " + ec.message());
  // A stale index would describe files that are about to be overwritten.
  fs::remove(fs::path(directory) / kIndexFileName, ec);
  if (ec) {
    throw InputError((fs::path(directory) / kIndexFileName).string() +
                     ": cannot remove the stale index: " + ec.message());
  }

  auto impl = std::make_unique<Impl>();
  impl->directory = directory;
  impl->metadata = impl_->metadata;
  for (const SensorSpec& s : sensors) {
    auto stream = std::make_unique<detail::StreamWriter>(s.name, s.kind);
    // A camera's file waits for its first frame, which says features or images.
    switch (s.kind) {
      case SensorKind::kImu: stream->open(directory, StreamPayload::kImu); break;
      case SensorKind::kGnss: stream->open(directory, StreamPayload::kGnss); break;
      case SensorKind::kLidar: stream->open(directory, StreamPayload::kPointClouds); break;
      case SensorKind::kCamera: break;
    }
    impl->streams.push_back(std::move(stream));
  }
  impl->open = true;
  impl_ = std::move(impl);
}

void FolderWriter::setMetadata(const YAML::Node& metadata) {
  impl_->metadata = YAML::Clone(metadata);
}

void FolderWriter::write(const Measurement& measurement) {
  if (!impl_->open) throw std::logic_error("FolderWriter::write: not open");
  detail::StreamWriter& stream = impl_->streamOf(measurement);
  if (!stream.isOpen()) stream.open(impl_->directory, stream.payloadFor(measurement.data));
  stream.write(measurement.data);
}

void FolderWriter::writeGroundTruth(const std::vector<GroundTruthPose>& poses) {
  if (!impl_->open) throw std::logic_error("FolderWriter::writeGroundTruth: not open");
  writeGroundTruthFile((fs::path(impl_->directory) / kGroundTruthFileName).string(), poses);
  impl_->has_ground_truth = true;
  impl_->ground_truth_count = poses.size();
}

void FolderWriter::close() {
  if (!impl_->open) return;
  DatasetIndex index;
  index.version = kFormatVersion;
  for (auto& stream : impl_->streams) {
    if (!stream->isOpen()) stream->open(impl_->directory, StreamPayload::kFeatures);
    stream->close();
    index.sensors.push_back(stream->info());
  }
  index.has_ground_truth = impl_->has_ground_truth;
  if (index.has_ground_truth) {
    index.ground_truth_file = kGroundTruthFileName;
    index.ground_truth_count = impl_->ground_truth_count;
  }
  index.metadata = impl_->metadata;
  impl_->open = false;
  writeIndex(impl_->directory, index);
}

bool FolderWriter::isOpen() const { return impl_->open; }

std::vector<StreamInfo> FolderWriter::streams() const {
  std::vector<StreamInfo> out;
  for (const auto& s : impl_->streams) {
    StreamInfo info = s->info();
    info.name = s->name();
    info.kind = s->kind();
    out.push_back(info);
  }
  return out;
}

}  // namespace vilog::dataset
