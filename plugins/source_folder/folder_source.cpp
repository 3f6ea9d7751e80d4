#include "folder_source.h"

#include <algorithm>
#include <filesystem>
#include <set>
#include <system_error>

#include "vilog/errors.h"

namespace vilog::sources {
namespace {

namespace fs = std::filesystem;

/// The plugin names of the built-in sensor plugins, which are also the stream kinds.
bool isBuiltInKindName(const std::string& plugin) {
  return dataset::parseSensorKind(plugin).has_value();
}

}  // namespace

ParamSchema FolderSource::parameters() const {
  return {ParamSpec::string("path",
                            "data-set folder written by `vilog sim --out` (relative to the "
                            "config's folder unless absolute)")
              .required()};
}

void FolderSource::configure(const YAML::Node& params, const PluginContext& context) {
  path_ = params["path"].as<std::string>();
  if (path_.empty()) {
    throw ConfigError(context.config_path + ".path", "a non-empty path of a data-set folder");
  }
  config_dir_ = context.config_dir;
  if (!context.config_path.empty()) config_path_ = context.config_path;
  log_ = context.log;
}

std::string FolderSource::resolvePath(const std::string& config_dir) const {
  const fs::path path(path_);
  if (path.is_absolute() || config_dir.empty()) return path.lexically_normal().string();
  return (fs::path(config_dir) / path).lexically_normal().string();
}

void FolderSource::open(const SourceContext& context) {
  if (path_.empty()) {
    throw ConfigError(config_path_ + ".path", "a data-set folder (the source is not configured)");
  }
  if (context.log != nullptr) log_ = context.log;
  directory_ = resolvePath(config_dir_.empty() ? context.config_dir : config_dir_);
  reader_.open(directory_);

  std::vector<std::string> names;
  for (const SensorRequest& request : context.sensors) {
    const dataset::StreamInfo* stream = reader_.findSensor(request.name);
    if (stream == nullptr) {
      std::string has;
      for (const auto& s : reader_.sensors()) {
        has += (has.empty() ? "" : ", ") + s.name + " (" + dataset::toString(s.kind) + ")";
      }
      throw ConfigError("sensors." + request.name,
                        "a sensor of the data set at '" + directory_ + "' (" +
                            config_path_ + ".path), which has: " +
                            (has.empty() ? std::string("no sensors") : has));
    }
    if (isBuiltInKindName(request.plugin) && request.plugin != dataset::toString(stream->kind)) {
      throw ConfigError("sensors." + request.name + ".plugin",
                        std::string("a plugin for a ") + dataset::toString(stream->kind) +
                            ": stream '" + request.name + "' of the data set at '" + directory_ +
                            "' is of kind " + dataset::toString(stream->kind) + ", not " +
                            request.plugin);
    }
    names.push_back(request.name);
  }
  for (const auto& s : reader_.sensors()) {
    if (std::find(names.begin(), names.end(), s.name) == names.end() && log_ != nullptr) {
      log_->info("data set stream '" + s.name + "' (" + dataset::toString(s.kind) +
                 ") is not a sensor of this run: skipped");
    }
  }
  reader_.select(names);
  open_ = true;
}

bool FolderSource::next(Measurement& out) { return open_ && reader_.next(out); }

std::optional<std::pair<Timestamp, Timestamp>> FolderSource::timeSpan() const {
  if (!open_) return std::nullopt;
  return reader_.timeSpan();
}

bool FolderSource::hasGroundTruth() const { return open_ && reader_.hasGroundTruth(); }

std::vector<GroundTruthPose> FolderSource::groundTruth() const {
  if (!open_) return {};
  return reader_.groundTruth();
}

void FolderSource::writeExtras(const std::string& directory) const {
  if (!open_) return;
  // What the data set holds besides its index, streams and ground truth (the simulator's
  // truth.yaml and outlier list): copied as it is, so that a data set written from this source
  // keeps it, and so that the conformance kit finds the truth of a fixture read from a folder.
  std::set<std::string> own{dataset::kIndexFileName};
  for (const dataset::StreamInfo& s : reader_.index().sensors) own.insert(s.file);
  if (!reader_.index().ground_truth_file.empty()) own.insert(reader_.index().ground_truth_file);
  std::error_code ec;
  fs::create_directories(directory, ec);
  for (const fs::directory_entry& entry : fs::directory_iterator(directory_)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_regular_file() || own.count(name)) continue;
    const fs::path target = fs::path(directory) / name;
    if (fs::exists(target) && fs::equivalent(target, entry.path())) continue;
    fs::copy_file(entry.path(), target, fs::copy_options::overwrite_existing);
  }
}

}  // namespace vilog::sources
