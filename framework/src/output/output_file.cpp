#include "output/output_file.h"

#include <cerrno>
#include <cstring>

#include "vilog/errors.h"

namespace vilog::kernel {

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  out_.open(path_, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!out_) {
    throw InputError("cannot open '" + path_ + "' for writing: " + std::strerror(errno));
  }
}

OutputFile::~OutputFile() {
  // Best effort only: a destructor must not throw. close() reports errors.
  if (out_.is_open()) {
    out_.write(pending_.data(), static_cast<std::streamsize>(pending_.size()));
    out_.flush();
  }
}

void OutputFile::flush() {
  if (!out_.is_open()) return;
  if (!pending_.empty()) {
    out_.write(pending_.data(), static_cast<std::streamsize>(pending_.size()));
    pending_.clear();
  }
  out_.flush();
  if (!out_) throw InputError("error writing '" + path_ + "'");
}

void OutputFile::close() {
  if (!out_.is_open()) return;
  flush();
  out_.close();
  if (!out_) throw InputError("error closing '" + path_ + "'");
}

}  // namespace vilog::kernel
