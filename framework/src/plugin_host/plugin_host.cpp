#include "plugin_host/plugin_host.h"

#include <algorithm>
#include <system_error>
#include <utility>

namespace vilog::kernel {
namespace fs = std::filesystem;

namespace {

fs::path identity(const fs::path& file) {
  std::error_code ec;
  fs::path canonical = fs::canonical(file, ec);
  return ec ? file : canonical;
}

// The regular files (or symlinks to one) named *.so directly in `dir`, sorted by name.
std::vector<fs::path> libraryFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path& file = it->path();
    std::error_code type_ec;
    if (file.extension() == ".so" && fs::is_regular_file(file, type_ec)) files.push_back(file);
  }
  std::sort(files.begin(), files.end(),
            [](const fs::path& a, const fs::path& b) { return a.filename() < b.filename(); });
  return files;
}

}  // namespace

PluginHost::PluginHost(const std::vector<SearchDir>& search_path) {
  std::vector<fs::path> seen;  // canonical paths of the files scanned
  for (const SearchDir& dir : search_path) {
    std::error_code ec;
    const bool exists = fs::is_directory(dir.dir, ec);
    search_path_.push_back(ScannedDir{dir, exists});
    if (!exists) continue;
    for (const fs::path& file : libraryFiles(dir.dir)) {
      const fs::path id = identity(file);
      if (std::find(seen.begin(), seen.end(), id) != seen.end()) continue;
      seen.push_back(id);
      scanFile(file);
    }
  }
}

PluginHost::~PluginHost() = default;
PluginHost::PluginHost(PluginHost&&) noexcept = default;
PluginHost& PluginHost::operator=(PluginHost&&) noexcept = default;

void PluginHost::scanFile(const fs::path& file) {
  try {
    PluginLibrary library = PluginLibrary::open(file);
    if (const PluginLibrary* first = findLibrary(library.info().name)) {
      refused_.push_back(RefusedFile{
          file, "duplicate plugin name '" + library.info().name + "': " + file.string() +
                    " and " + first->info().file.string() + " both provide it; the first one in "
                    "search order (" + first->info().file.string() + ") is used"});
      return;  // `library` is released here: the duplicate is unloaded again
    }
    libraries_.push_back(std::move(library));
  } catch (const PluginError& e) {
    refused_.push_back(RefusedFile{file, e.reason()});
  } catch (const std::exception& e) {
    refused_.push_back(RefusedFile{file, std::string("cannot be scanned: ") + e.what()});
  }
}

std::vector<PluginInfo> PluginHost::plugins() const {
  std::vector<PluginInfo> infos;
  infos.reserve(libraries_.size());
  for (const PluginLibrary& library : libraries_) infos.push_back(library.info());
  return infos;
}

const PluginLibrary* PluginHost::findLibrary(const std::string& name) const {
  for (const PluginLibrary& library : libraries_) {
    if (library.info().name == name) return &library;
  }
  return nullptr;
}

const PluginInfo* PluginHost::find(const std::string& name) const {
  const PluginLibrary* library = findLibrary(name);
  return library != nullptr ? &library->info() : nullptr;
}

std::shared_ptr<Plugin> PluginHost::createPlugin(const std::string& name,
                                                 std::optional<PluginKind> expected_kind) const {
  const PluginLibrary* library = findLibrary(name);
  if (library == nullptr) {
    std::string message = "no plugin named '" + name + "' in the search path (";
    for (std::size_t i = 0; i < search_path_.size(); ++i) {
      if (i > 0) message += ", ";
      message += search_path_[i].dir.dir.string();
      if (!search_path_[i].exists) message += " [missing]";
    }
    message += ")";
    std::string found;
    for (const PluginLibrary& other : libraries_) {
      if (other.info().kind != expected_kind.value_or(other.info().kind)) continue;
      found += (found.empty() ? "" : ", ") + other.info().name;
    }
    message += expected_kind ? std::string("; ") + toString(*expected_kind) + " plugins found: "
                             : std::string("; plugins found: ");
    message += found.empty() ? std::string("none") : found;
    // A refused file whose name mentions the plugin is most likely the one that was meant.
    for (const RefusedFile& refused : refused_) {
      if (refused.file.filename().string().find(name) != std::string::npos) {
        message += "; refused: " + refused.file.string() + ": " + refused.reason;
      }
    }
    throw PluginError(message);
  }
  const PluginInfo& info = library->info();
  if (expected_kind && info.kind != *expected_kind) {
    throw PluginError(info.file.string(), "plugin '" + name + "' is a " + toString(info.kind) +
                                              " plugin, but a " + toString(*expected_kind) +
                                              " plugin was asked for");
  }
  return library->createInstance();
}

void PluginHost::throwNotOfInterface(const std::string& name, PluginKind expected_kind) const {
  const PluginLibrary* library = findLibrary(name);
  throw PluginError(library != nullptr ? library->info().file.string() : std::string("?"),
                    "the ABI record of plugin '" + name + "' says it is a " +
                        toString(expected_kind) +
                        " plugin, but the object its factory made does not implement that "
                        "interface");
}

}  // namespace vilog::kernel
