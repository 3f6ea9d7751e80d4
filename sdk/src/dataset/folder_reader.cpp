#include "vilog/dataset/folder_reader.h"

#include <algorithm>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "stream_reader.h"
#include "vilog/dataset/ground_truth_file.h"
#include "vilog/errors.h"

namespace vilog::dataset {
namespace {

namespace fs = std::filesystem;

/// One selected stream with its look-ahead record.
struct ActiveStream {
  detail::StreamReader reader;
  Measurement head;
  bool has_head = false;
  bool done = false;
};

}  // namespace

struct FolderReader::Impl {
  std::string directory;
  DatasetIndex index;
  std::vector<std::unique_ptr<ActiveStream>> active;
  std::vector<GroundTruthPose> ground_truth;
  bool started = false;
};

FolderReader::FolderReader() : impl_(std::make_unique<Impl>()) {}
FolderReader::~FolderReader() = default;

void FolderReader::open(const std::string& directory) {
  auto impl = std::make_unique<Impl>();
  impl->directory = directory;
  impl->index = readIndex(directory);
  for (const StreamInfo& info : impl->index.sensors) {
    auto stream = std::make_unique<ActiveStream>();
    stream->reader.open(directory, info);
    stream->head.sensor = info.name;
    impl->active.push_back(std::move(stream));
  }
  if (impl->index.has_ground_truth) {
    const std::string path = (fs::path(directory) / impl->index.ground_truth_file).string();
    impl->ground_truth = readGroundTruthFile(path);
    if (impl->ground_truth.size() != impl->index.ground_truth_count) {
      throw InputError(path + ": " + std::to_string(impl->ground_truth.size()) +
                       " poses, dataset.yaml says " +
                       std::to_string(impl->index.ground_truth_count) + " (truncated file?)");
    }
  }
  impl_ = std::move(impl);
}

void FolderReader::select(const std::vector<std::string>& names) {
  if (impl_->started) throw std::logic_error("FolderReader::select: called after next()");
  std::set<std::string> seen;
  std::vector<std::unique_ptr<ActiveStream>> kept;
  for (const std::string& name : names) {
    if (!seen.insert(name).second) {
      throw std::invalid_argument("FolderReader::select: stream '" + name + "' named twice");
    }
    auto it = std::find_if(impl_->active.begin(), impl_->active.end(),
                           [&](const auto& s) { return s && s->reader.info().name == name; });
    if (it == impl_->active.end()) {
      throw std::invalid_argument("FolderReader::select: data set '" + impl_->directory +
                                  "' has no stream '" + name + "'");
    }
    kept.push_back(std::move(*it));
  }
  impl_->active = std::move(kept);  // the others close with their destructors
}

const std::vector<StreamInfo>& FolderReader::sensors() const { return impl_->index.sensors; }

const StreamInfo* FolderReader::findSensor(const std::string& name) const {
  for (const StreamInfo& info : impl_->index.sensors) {
    if (info.name == name) return &info;
  }
  return nullptr;
}

bool FolderReader::next(Measurement& out) {
  impl_->started = true;
  ActiveStream* best = nullptr;
  Timestamp best_stamp = 0;
  for (auto& stream : impl_->active) {
    if (!stream->has_head && !stream->done) {
      stream->has_head = stream->reader.read(stream->head.data);
      stream->done = !stream->has_head;
      if (stream->done) stream->reader.close();
    }
    if (!stream->has_head) continue;
    const Timestamp stamp = stampOf(stream->head.data);
    // Strictly earlier wins: on a tie the stream listed first keeps its place.
    if (best == nullptr || stamp < best_stamp) {
      best = stream.get();
      best_stamp = stamp;
    }
  }
  if (best == nullptr) return false;
  out.sensor = best->head.sensor;
  out.data = std::move(best->head.data);
  best->has_head = false;
  return true;
}

std::optional<std::pair<Timestamp, Timestamp>> FolderReader::timeSpan() const {
  std::optional<std::pair<Timestamp, Timestamp>> span;
  for (const auto& stream : impl_->active) {
    const StreamInfo& info = stream->reader.info();
    if (info.count == 0) continue;
    if (!span) {
      span = std::make_pair(info.first_stamp, info.last_stamp);
    } else {
      span->first = std::min(span->first, info.first_stamp);
      span->second = std::max(span->second, info.last_stamp);
    }
  }
  return span;
}

bool FolderReader::hasGroundTruth() const { return impl_->index.has_ground_truth; }

const std::vector<GroundTruthPose>& FolderReader::groundTruth() const {
  return impl_->ground_truth;
}

const DatasetIndex& FolderReader::index() const { return impl_->index; }

const std::string& FolderReader::directory() const { return impl_->directory; }

}  // namespace vilog::dataset
