// Buffered sequential file access for the data-set streams: large buffers, byte offsets for
// error messages, and every failure turned into an InputError naming the file.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace vilog::dataset::detail {

/// A file written sequentially through a 1 MiB buffer. Errors (cannot create, cannot write,
/// disk full at flush or close) throw InputError naming the path.
class OutputFile {
 public:
  OutputFile() = default;
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// Creates (truncates) `path` for writing.
  void open(const std::string& path);
  /// Appends `size` bytes.
  void write(const void* data, std::size_t size);
  void write(const std::string& text) { write(text.data(), text.size()); }
  /// Flushes and closes; a no-op when not open.
  void close();
  bool isOpen() const { return file_ != nullptr; }
  const std::string& path() const { return path_; }

 private:
  void flushBuffer();

  std::FILE* file_ = nullptr;
  std::string path_;
  std::vector<char> buffer_;
  std::size_t used_ = 0;
};

/// A file read sequentially through a 1 MiB buffer, knowing its size and the current offset.
class InputFile {
 public:
  InputFile() = default;
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  /// Opens `path`; throws InputError naming it when it does not exist or cannot be read.
  void open(const std::string& path);
  void close();
  /// Reads up to `size` bytes into `out`; returns how many were read (fewer only at the end).
  std::size_t read(void* out, std::size_t size);
  /// Reads one line without its '\n' (and without a trailing '\r'); false at the end of file.
  bool readLine(std::string& line);
  /// The offset of the next byte to read.
  std::uint64_t offset() const { return offset_; }
  /// The size of the file when it was opened.
  std::uint64_t size() const { return size_; }
  /// Bytes left from offset() to the end.
  std::uint64_t remaining() const { return size_ > offset_ ? size_ - offset_ : 0; }
  const std::string& path() const { return path_; }

 private:
  bool fill();

  std::FILE* file_ = nullptr;
  std::string path_;
  std::vector<char> buffer_;
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
  std::uint64_t offset_ = 0;
  std::uint64_t size_ = 0;
};

}  // namespace vilog::dataset::detail
