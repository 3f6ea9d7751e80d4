#include "buffered_file.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "vilog/errors.h"

namespace vilog::dataset::detail {
namespace {

constexpr std::size_t kBufferBytes = 1 << 20;

std::string systemReason() { return std::strerror(errno); }

}  // namespace

OutputFile::~OutputFile() {
  // Destroyed without close() (an exception is on its way): release the handle quietly.
  if (file_ != nullptr) std::fclose(file_);
}

void OutputFile::open(const std::string& path) {
  close();
  path_ = path;
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    throw InputError(path + ": cannot create the file: " + systemReason());
  }
  buffer_.resize(kBufferBytes);
  used_ = 0;
}

void OutputFile::write(const void* data, std::size_t size) {
  const char* bytes = static_cast<const char*>(data);
  if (used_ + size > buffer_.size()) {
    flushBuffer();
    if (size >= buffer_.size()) {
      if (std::fwrite(bytes, 1, size, file_) != size) {
        throw InputError(path_ + ": cannot write: " + systemReason());
      }
      return;
    }
  }
  std::memcpy(buffer_.data() + used_, bytes, size);
  used_ += size;
}

void OutputFile::flushBuffer() {
  if (used_ > 0 && std::fwrite(buffer_.data(), 1, used_, file_) != used_) {
    throw InputError(path_ + ": cannot write: " + systemReason());
  }
  used_ = 0;
}

void OutputFile::close() {
  if (file_ == nullptr) return;
  std::FILE* file = file_;
  try {
    flushBuffer();
  } catch (...) {
    std::fclose(file);
    file_ = nullptr;
    throw;
  }
  file_ = nullptr;
  if (std::fclose(file) != 0) {
    throw InputError(path_ + ": cannot write: " + systemReason());
  }
}

InputFile::~InputFile() { close(); }

void InputFile::open(const std::string& path) {
  close();
  path_ = path;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path + ": is a folder, expected a file");
  }
  file_ = std::fopen(path.c_str(), "rb");
  if (file_ == nullptr) {
    throw InputError(path + ": cannot open the file: " + systemReason());
  }
  const auto size = std::filesystem::file_size(path, ec);
  size_ = ec ? 0 : static_cast<std::uint64_t>(size);
  buffer_.resize(kBufferBytes);
  begin_ = end_ = 0;
  offset_ = 0;
}

void InputFile::close() {
  if (file_ != nullptr) std::fclose(file_);
  file_ = nullptr;
}

bool InputFile::fill() {
  if (file_ == nullptr) return false;
  begin_ = 0;
  end_ = std::fread(buffer_.data(), 1, buffer_.size(), file_);
  if (end_ == 0 && std::ferror(file_)) {
    throw InputError(path_ + ": read error at byte offset " + std::to_string(offset_) + ": " +
                     systemReason());
  }
  return end_ > 0;
}

std::size_t InputFile::read(void* out, std::size_t size) {
  char* dst = static_cast<char*>(out);
  std::size_t done = 0;
  while (done < size) {
    if (begin_ == end_) {
      // Large reads go straight into the caller's memory.
      if (size - done >= buffer_.size() && file_ != nullptr) {
        const std::size_t n = std::fread(dst + done, 1, size - done, file_);
        if (n == 0 && std::ferror(file_)) {
          throw InputError(path_ + ": read error at byte offset " + std::to_string(offset_) +
                           ": " + systemReason());
        }
        done += n;
        offset_ += n;
        if (n == 0) break;
        continue;
      }
      if (!fill()) break;
    }
    const std::size_t n = std::min(size - done, end_ - begin_);
    std::memcpy(dst + done, buffer_.data() + begin_, n);
    begin_ += n;
    done += n;
    offset_ += n;
  }
  return done;
}

bool InputFile::readLine(std::string& line) {
  line.clear();
  bool any = false;
  while (true) {
    if (begin_ == end_ && !fill()) break;
    any = true;
    const char* start = buffer_.data() + begin_;
    const void* newline = std::memchr(start, '\n', end_ - begin_);
    if (newline != nullptr) {
      const std::size_t n = static_cast<const char*>(newline) - start;
      line.append(start, n);
      begin_ += n + 1;
      offset_ += n + 1;
      break;
    }
    line.append(start, end_ - begin_);
    offset_ += end_ - begin_;
    begin_ = end_;
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return any;
}

}  // namespace vilog::dataset::detail
