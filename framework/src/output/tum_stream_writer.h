#pragma once
#include <cstddef>
#include <string>

#include "output/output_file.h"
#include "output/window_record.h"

namespace vilog::kernel {

/// Streams keyframe poses into a TUM trajectory file (`t x y z qx qy qz qw`, what evo and
/// `vilog eval` read) through eval::writeTumTrajectory: the stamp in seconds with nine decimals
/// (never exponent notation), position and quaternion in fixed notation with nine decimals
/// (1 nm and 1e-9, finer than any estimate). The quaternion is normalised before it is written.
/// Poses must come in non-decreasing stamp order. The lines reach the disk on flush().
class TumStreamWriter {
 public:
  /// Opens (truncates) the file; throws vilog::InputError when it cannot.
  explicit TumStreamWriter(const std::string& path);

  /// Queues one line. Refuses, with std::runtime_error naming the keyframe and its stamp (an
  /// internal failure: the estimator produced it), a pose with a non-finite value, a position
  /// beyond 1e15 m (nine fixed decimals no longer hold it), a quaternion of (near) zero norm, or
  /// a stamp before the previous line's. A refused pose writes nothing.
  void write(const KeyframeEstimate& keyframe);
  /// Writes the queued lines (vilog::InputError on a write failure).
  void flush() { file_.flush(); }
  /// Flushes and closes the file.
  void close() { file_.close(); }
  /// Lines written (or queued) so far.
  std::size_t size() const { return lines_; }
  const std::string& path() const { return file_.path(); }

 private:
  OutputFile file_;
  std::size_t lines_ = 0;
  Timestamp last_stamp_ = 0;
};

}  // namespace vilog::kernel
