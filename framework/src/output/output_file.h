#pragma once
#include <fstream>
#include <string>

namespace vilog::kernel {

/// One file of the run's output folder, written as the run goes. Text is appended to a pending
/// buffer and reaches the file on flush() (once a window), so that what is on disk always ends
/// with a complete line. Opening truncates the file. Every failure (cannot open, cannot write)
/// throws vilog::InputError naming the file.
class OutputFile {
 public:
  explicit OutputFile(std::string path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// Queues text; nothing is written before flush().
  void append(const std::string& text) { pending_ += text; }
  /// Writes the queued text and flushes the stream.
  void flush();
  /// flush(), then closes the file; later calls do nothing.
  void close();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ofstream out_;
  std::string pending_;
};

}  // namespace vilog::kernel
