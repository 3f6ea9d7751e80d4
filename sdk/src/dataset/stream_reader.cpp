#include "stream_reader.h"

#include <cmath>
#include <cstring>
#include <filesystem>

#include "binary_codec.h"
#include "number_text.h"
#include "stream_format.h"
#include "vilog/errors.h"

namespace vilog::dataset::detail {
namespace {

const char* const kImuColumns[] = {"stamp_ns", "gx", "gy", "gz", "ax", "ay", "az"};
const char* const kGnssColumns[] = {"stamp_ns", "lat_deg", "lon_deg", "h_m", "status",
                                    "cov_ee",   "cov_en",  "cov_eu",  "cov_ne", "cov_nn",
                                    "cov_nu",   "cov_ue",  "cov_un",  "cov_uu"};

std::string stampText(Timestamp stamp) { return "stamp " + std::to_string(stamp) + " ns"; }

}  // namespace

void StreamReader::open(const std::string& directory, const StreamInfo& info) {
  info_ = info;
  file_.open((std::filesystem::path(directory) / info.file).string());
  line_number_ = 0;
  records_ = 0;
  have_stamp_ = false;
  ended_ = false;
  if (const char* magic = magicOf(info.payload)) {
    unsigned char header[kBinaryHeaderBytes];
    if (file_.read(header, sizeof header) != sizeof header) {
      throw InputError(file_.path() + ": truncated header: " + std::to_string(file_.size()) +
                       " bytes, a " + toString(info.payload) + " file starts with " +
                       std::to_string(kBinaryHeaderBytes));
    }
    if (std::memcmp(header, magic, 8) != 0) {
      throw InputError(file_.path() + ": byte offset 0: not a vilog " + toString(info.payload) +
                       " file (magic is not '" + magic + "')");
    }
    const std::uint32_t version = getU32(header + 8);
    if (version != static_cast<std::uint32_t>(kFormatVersion)) {
      throw InputError(file_.path() + ": byte offset 8: format version " +
                       std::to_string(version) + " is not supported (this vilog reads version " +
                       std::to_string(kFormatVersion) + ")");
    }
    if (getU32(header + 12) != itemBytesOf(info.payload)) {
      throw InputError(file_.path() + ": byte offset 12: item size " +
                       std::to_string(getU32(header + 12)) + ", expected " +
                       std::to_string(itemBytesOf(info.payload)));
    }
  } else {
    const char* expected = info.payload == StreamPayload::kImu ? kImuCsvHeader : kGnssCsvHeader;
    if (!file_.readLine(line_)) {
      throw InputError(file_.path() + ":1: empty file, expected the header '" +
                       std::string(expected) + "'");
    }
    line_number_ = 1;
    if (line_ != expected) {
      throw InputError(file_.path() + ":1: header is '" + line_ + "', expected '" + expected +
                       "'");
    }
  }
}

std::string StreamReader::lineWhere() const {
  return file_.path() + ":" + std::to_string(line_number_);
}

std::string StreamReader::byteWhere(std::uint64_t offset, bool with_stamp) const {
  std::string where = file_.path() + ": byte offset " + std::to_string(offset) + " (" +
                      recordNameOf(info_.payload) + " " + std::to_string(records_ + 1);
  if (with_stamp) where += ", " + stampText(record_stamp_);
  return where + ")";
}

void StreamReader::checkStamp(Timestamp stamp, const std::string& where) {
  if (have_stamp_ && stamp < last_stamp_) {
    throw InputError(where + ": " + stampText(stamp) + " is before the previous stamp " +
                     std::to_string(last_stamp_) + " ns of the stream (stamps must not decrease)");
  }
  if (!have_stamp_ && info_.count > 0 && stamp != info_.first_stamp) {
    throw InputError(where + ": first " + stampText(stamp) + " differs from first_stamp_ns " +
                     std::to_string(info_.first_stamp) + " of dataset.yaml");
  }
  have_stamp_ = true;
  last_stamp_ = stamp;
}

void StreamReader::checkEnd(const std::string& where) {
  ended_ = true;
  if (records_ != info_.count) {
    throw InputError(where + ": the file ends after " + std::to_string(records_) + " " +
                     recordNameOf(info_.payload) + " records, dataset.yaml says " +
                     std::to_string(info_.count) +
                     (records_ < info_.count ? " (truncated file?)" : ""));
  }
  if (records_ > 0 && last_stamp_ != info_.last_stamp) {
    throw InputError(where + ": last stamp " + std::to_string(last_stamp_) +
                     " ns differs from last_stamp_ns " + std::to_string(info_.last_stamp) +
                     " of dataset.yaml");
  }
}

bool StreamReader::read(MeasurementData& out) {
  if (ended_) return false;
  bool got = false;
  switch (info_.payload) {
    case StreamPayload::kImu:
    case StreamPayload::kGnss: got = readCsvRecord(out); break;
    case StreamPayload::kFeatures: got = readFeatures(out); break;
    case StreamPayload::kImages: got = readImage(out); break;
    case StreamPayload::kPointClouds: got = readCloud(out); break;
  }
  if (!got) {
    const bool csv =
        info_.payload == StreamPayload::kImu || info_.payload == StreamPayload::kGnss;
    checkEnd(csv ? file_.path() + ":" + std::to_string(line_number_)
                 : file_.path() + ": byte offset " + std::to_string(file_.offset()));
    return false;
  }
  ++records_;
  return true;
}

bool StreamReader::readCsvRecord(MeasurementData& out) {
  const bool imu = info_.payload == StreamPayload::kImu;
  const char* const* columns = imu ? kImuColumns : kGnssColumns;
  const std::size_t expected = imu ? 7 : 14;
  while (true) {
    if (!file_.readLine(line_)) return false;
    ++line_number_;
    std::size_t first = line_.find_first_not_of(" \t");
    if (first == std::string::npos || line_[first] == '#') continue;  // blank or comment
    break;
  }
  splitFields(line_, ',', fields_);
  if (fields_.size() != expected) {
    throw InputError(lineWhere() + ": " + std::to_string(fields_.size()) + " fields, expected " +
                     std::to_string(expected) + " (" +
                     (imu ? kImuCsvHeader : kGnssCsvHeader) + "): '" + line_ + "'");
  }
  Timestamp stamp = 0;
  if (!parseInt(fields_[0], stamp)) {
    throw InputError(lineWhere() + ": stamp_ns '" + std::string(fields_[0]) +
                     "' is not an integer number of nanoseconds");
  }
  const std::string where = lineWhere() + " (" + stampText(stamp) + ")";
  double values[14];
  for (std::size_t i = 1; i < expected; ++i) {
    if (!imu && i == 4) continue;  // status, an integer
    if (!parseDouble(fields_[i], values[i])) {
      throw InputError(where + ": " + columns[i] + " '" + std::string(fields_[i]) +
                       "' is not a number");
    }
    if (!std::isfinite(values[i])) {
      throw InputError(where + ": " + columns[i] + " is " +
                       (std::isnan(values[i]) ? "NaN" : "infinite"));
    }
  }
  checkStamp(stamp, where);
  if (imu) {
    ImuSample m;
    m.stamp = stamp;
    m.gyro_b = Eigen::Vector3d(values[1], values[2], values[3]);
    m.accel_b = Eigen::Vector3d(values[4], values[5], values[6]);
    out = m;
  } else {
    GnssFix m;
    m.stamp = stamp;
    m.lat_deg = values[1];
    m.lon_deg = values[2];
    m.h_m = values[3];
    if (!parseInt(fields_[4], m.status)) {
      throw InputError(where + ": status '" + std::string(fields_[4]) + "' is not an integer");
    }
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) m.cov_enu(r, c) = values[5 + 3 * r + c];
    }
    out = m;
  }
  return true;
}

bool StreamReader::readExact(void* out, std::size_t size, const char* what,
                             bool at_record_start) {
  const std::uint64_t offset = file_.offset();
  const std::size_t n = file_.read(out, size);
  if (n == size) return true;
  if (n == 0 && at_record_start) return false;
  throw InputError(byteWhere(offset, !at_record_start) + ": truncated " + what + ": " +
                   std::to_string(n) + " of " + std::to_string(size) + " bytes");
}

bool StreamReader::readFeatures(MeasurementData& out) {
  record_offset_ = file_.offset();
  unsigned char header[kFrameHeaderBytes];
  if (!readExact(header, sizeof header, "frame header", true)) return false;
  FeatureFrame m;
  m.stamp = record_stamp_ = getI64(header);
  m.width = getI32(header + 8);
  m.height = getI32(header + 12);
  const std::uint32_t count = getU32(header + 16);
  const std::string where = byteWhere(record_offset_, true);
  if (m.width < 0 || m.height < 0) {
    throw InputError(where + ": negative image size " + std::to_string(m.width) + "x" +
                     std::to_string(m.height));
  }
  const std::uint64_t bytes = static_cast<std::uint64_t>(count) * kFeatureBytes;
  if (bytes > file_.remaining()) {
    throw InputError(where + ": truncated: " + std::to_string(count) + " features need " +
                     std::to_string(bytes) + " bytes, " + std::to_string(file_.remaining()) +
                     " left in the file");
  }
  checkStamp(m.stamp, where);
  bytes_.resize(bytes);
  readExact(bytes_.data(), bytes, "features", false);
  m.features.resize(count);
  const unsigned char* p = bytes_.data();
  for (std::uint32_t i = 0; i < count; ++i, p += kFeatureBytes) {
    Feature& f = m.features[i];
    f.id = getU64(p);
    f.uv = Eigen::Vector2d(getF64(p + 8), getF64(p + 16));
    f.velocity_px = Eigen::Vector2d(getF64(p + 24), getF64(p + 32));
    if (!f.uv.allFinite() || !f.velocity_px.allFinite()) {
      throw InputError(where + ": feature " + std::to_string(i) + " (id " +
                       std::to_string(f.id) + ", byte offset " +
                       std::to_string(record_offset_ + kFrameHeaderBytes + i * kFeatureBytes) +
                       ") has a NaN or infinite value");
    }
  }
  out = std::move(m);
  return true;
}

bool StreamReader::readImage(MeasurementData& out) {
  record_offset_ = file_.offset();
  unsigned char header[kImageHeaderBytes];
  if (!readExact(header, sizeof header, "image header", true)) return false;
  Image m;
  m.stamp = record_stamp_ = getI64(header);
  m.width = getI32(header + 8);
  m.height = getI32(header + 12);
  m.channels = getI32(header + 16);
  m.step = getI32(header + 20);
  const std::uint64_t bytes = getU64(header + 24);
  const std::string where = byteWhere(record_offset_, true);
  if (m.width < 0 || m.height < 0 || m.channels < 1 ||
      static_cast<long long>(m.step) < static_cast<long long>(m.width) * m.channels ||
      bytes != static_cast<std::uint64_t>(m.step) * static_cast<std::uint64_t>(m.height)) {
    throw InputError(where + ": inconsistent image header (width " + std::to_string(m.width) +
                     ", height " + std::to_string(m.height) + ", channels " +
                     std::to_string(m.channels) + ", step " + std::to_string(m.step) +
                     ", bytes " + std::to_string(bytes) + ")");
  }
  if (bytes > file_.remaining()) {
    throw InputError(where + ": truncated: the image needs " + std::to_string(bytes) +
                     " bytes, " + std::to_string(file_.remaining()) + " left in the file");
  }
  checkStamp(m.stamp, where);
  m.data.resize(bytes);
  readExact(m.data.data(), bytes, "image data", false);
  out = std::move(m);
  return true;
}

bool StreamReader::readCloud(MeasurementData& out) {
  record_offset_ = file_.offset();
  unsigned char header[kCloudHeaderBytes];
  if (!readExact(header, sizeof header, "cloud header", true)) return false;
  PointCloud m;
  m.stamp = record_stamp_ = getI64(header);
  const std::uint32_t count = getU32(header + 8);
  const std::string where = byteWhere(record_offset_, true);
  const std::uint64_t bytes = static_cast<std::uint64_t>(count) * kPointBytes;
  if (bytes > file_.remaining()) {
    throw InputError(where + ": truncated: " + std::to_string(count) + " points need " +
                     std::to_string(bytes) + " bytes, " + std::to_string(file_.remaining()) +
                     " left in the file");
  }
  checkStamp(m.stamp, where);
  bytes_.resize(bytes);
  readExact(bytes_.data(), bytes, "points", false);
  m.points.resize(count);
  const unsigned char* p = bytes_.data();
  for (std::uint32_t i = 0; i < count; ++i, p += kPointBytes) {
    LidarPoint& q = m.points[i];
    q.x = getF32(p);
    q.y = getF32(p + 4);
    q.z = getF32(p + 8);
    q.intensity = getF32(p + 12);
    q.time_offset_s = getF32(p + 16);
    q.ring = getU16(p + 20);
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z) ||
        !std::isfinite(q.intensity) || !std::isfinite(q.time_offset_s)) {
      throw InputError(where + ": point " + std::to_string(i) + " (byte offset " +
                       std::to_string(record_offset_ + kCloudHeaderBytes + i * kPointBytes) +
                       ") has a NaN or infinite value");
    }
  }
  out = std::move(m);
  return true;
}

}  // namespace vilog::dataset::detail
