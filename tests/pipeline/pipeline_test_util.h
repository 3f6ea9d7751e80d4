#pragma once
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace vilog::kernel::testing {

/// A fresh scratch folder for one test, removed when the object goes.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("vilog_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }

  /// Writes `text` into a file of the folder and returns its path.
  std::string write(const std::string& file, const std::string& text) const {
    const auto p = path_ / file;
    std::ofstream(p) << text;
    return p.string();
  }

 private:
  std::filesystem::path path_;
};

}  // namespace vilog::kernel::testing
