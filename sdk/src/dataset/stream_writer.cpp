#include "stream_writer.h"

#include <cmath>
#include <filesystem>

#include "binary_codec.h"
#include "number_text.h"
#include "stream_format.h"
#include "vilog/errors.h"

namespace vilog::dataset::detail {
namespace {

template <class Derived>
bool allFinite(const Eigen::MatrixBase<Derived>& m) {
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    if (!std::isfinite(m.derived().data()[i])) return false;
  }
  return true;
}

}  // namespace

void StreamWriter::open(const std::string& directory, StreamPayload payload) {
  info_.name = name_;
  info_.kind = kind_;
  info_.payload = payload;
  info_.file = fileNameOf(name_, payload);
  info_.count = 0;
  info_.first_stamp = info_.last_stamp = 0;
  file_.open((std::filesystem::path(directory) / info_.file).string());
  if (const char* magic = magicOf(payload)) {
    unsigned char header[kBinaryHeaderBytes];
    std::memcpy(header, magic, 8);
    putU32(header + 8, static_cast<std::uint32_t>(kFormatVersion));
    putU32(header + 12, itemBytesOf(payload));
    file_.write(header, sizeof header);
  } else {
    file_.write(std::string(payload == StreamPayload::kImu ? kImuCsvHeader : kGnssCsvHeader) +
                "\n");
  }
}

void StreamWriter::fail(Timestamp stamp, const std::string& message) const {
  throw InputError("data set '" + file_.path() + "': sensor '" + name_ + "', stamp " +
                   std::to_string(stamp) + " ns: " + message);
}

StreamPayload StreamWriter::payloadFor(const MeasurementData& data) const {
  StreamPayload payload = StreamPayload::kImu;
  if (std::holds_alternative<FeatureFrame>(data)) payload = StreamPayload::kFeatures;
  if (std::holds_alternative<Image>(data)) payload = StreamPayload::kImages;
  if (std::holds_alternative<PointCloud>(data)) payload = StreamPayload::kPointClouds;
  if (std::holds_alternative<GnssFix>(data)) payload = StreamPayload::kGnss;
  if (!payloadFitsKind(payload, kind_)) {
    throw InputError("data set: sensor '" + name_ + "' (kind " + toString(kind_) +
                     "), stamp " + std::to_string(stampOf(data)) + " ns: cannot hold a " +
                     recordNameOf(payload));
  }
  return payload;
}

void StreamWriter::write(const MeasurementData& data) {
  const StreamPayload payload = payloadFor(data);
  const Timestamp stamp = stampOf(data);
  if (payload != info_.payload) {
    fail(stamp, std::string("a ") + recordNameOf(payload) + " in a stream of " +
                    toString(info_.payload) +
                    " (a camera stream holds features or images, not both)");
  }
  if (info_.count > 0 && stamp < info_.last_stamp) {
    fail(stamp, "stamp is before the stream's previous stamp " +
                    std::to_string(info_.last_stamp) + " ns (stamps must not decrease)");
  }
  switch (payload) {
    case StreamPayload::kImu: writeImu(std::get<ImuSample>(data)); break;
    case StreamPayload::kGnss: writeGnss(std::get<GnssFix>(data)); break;
    case StreamPayload::kFeatures: writeFeatures(std::get<FeatureFrame>(data)); break;
    case StreamPayload::kImages: writeImage(std::get<Image>(data)); break;
    case StreamPayload::kPointClouds: writeCloud(std::get<PointCloud>(data)); break;
  }
  if (info_.count == 0) info_.first_stamp = stamp;
  info_.last_stamp = stamp;
  ++info_.count;
}

void StreamWriter::writeImu(const ImuSample& m) {
  if (!allFinite(m.gyro_b) || !allFinite(m.accel_b)) fail(m.stamp, "non-finite IMU value");
  line_.clear();
  appendInt(line_, m.stamp);
  for (int i = 0; i < 3; ++i) {
    line_ += ',';
    appendDouble(line_, m.gyro_b[i]);
  }
  for (int i = 0; i < 3; ++i) {
    line_ += ',';
    appendDouble(line_, m.accel_b[i]);
  }
  line_ += '\n';
  file_.write(line_);
}

void StreamWriter::writeGnss(const GnssFix& m) {
  if (!std::isfinite(m.lat_deg) || !std::isfinite(m.lon_deg) || !std::isfinite(m.h_m) ||
      !allFinite(m.cov_enu)) {
    fail(m.stamp, "non-finite GNSS value");
  }
  line_.clear();
  appendInt(line_, m.stamp);
  for (double v : {m.lat_deg, m.lon_deg, m.h_m}) {
    line_ += ',';
    appendDouble(line_, v);
  }
  line_ += ',';
  appendInt(line_, m.status);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      line_ += ',';
      appendDouble(line_, m.cov_enu(r, c));
    }
  }
  line_ += '\n';
  file_.write(line_);
}

void StreamWriter::writeFeatures(const FeatureFrame& m) {
  if (m.width < 0 || m.height < 0) fail(m.stamp, "negative image size");
  if (m.features.size() > 0xffffffffu) fail(m.stamp, "more than 2^32-1 features");
  bytes_.resize(kFrameHeaderBytes + kFeatureBytes * m.features.size());
  unsigned char* p = bytes_.data();
  putI64(p, m.stamp);
  putI32(p + 8, m.width);
  putI32(p + 12, m.height);
  putU32(p + 16, static_cast<std::uint32_t>(m.features.size()));
  p += kFrameHeaderBytes;
  for (const Feature& f : m.features) {
    if (!allFinite(f.uv) || !allFinite(f.velocity_px)) {
      fail(m.stamp, "non-finite value of feature " + std::to_string(f.id));
    }
    putU64(p, f.id);
    putF64(p + 8, f.uv.x());
    putF64(p + 16, f.uv.y());
    putF64(p + 24, f.velocity_px.x());
    putF64(p + 32, f.velocity_px.y());
    p += kFeatureBytes;
  }
  file_.write(bytes_.data(), bytes_.size());
}

void StreamWriter::writeImage(const Image& m) {
  if (m.width < 0 || m.height < 0 || m.channels < 1 ||
      static_cast<long long>(m.step) < static_cast<long long>(m.width) * m.channels) {
    fail(m.stamp, "inconsistent image (width " + std::to_string(m.width) + ", height " +
                      std::to_string(m.height) + ", channels " + std::to_string(m.channels) +
                      ", step " + std::to_string(m.step) + ")");
  }
  const std::uint64_t bytes = static_cast<std::uint64_t>(m.step) * m.height;
  if (m.data.size() != bytes) {
    fail(m.stamp, "image data has " + std::to_string(m.data.size()) +
                      " bytes, step × height is " + std::to_string(bytes));
  }
  unsigned char header[kImageHeaderBytes];
  putI64(header, m.stamp);
  putI32(header + 8, m.width);
  putI32(header + 12, m.height);
  putI32(header + 16, m.channels);
  putI32(header + 20, m.step);
  putU64(header + 24, bytes);
  file_.write(header, sizeof header);
  file_.write(m.data.data(), m.data.size());
}

void StreamWriter::writeCloud(const PointCloud& m) {
  if (m.points.size() > 0xffffffffu) fail(m.stamp, "more than 2^32-1 points");
  bytes_.resize(kCloudHeaderBytes + kPointBytes * m.points.size());
  unsigned char* p = bytes_.data();
  putI64(p, m.stamp);
  putU32(p + 8, static_cast<std::uint32_t>(m.points.size()));
  p += kCloudHeaderBytes;
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    const LidarPoint& q = m.points[i];
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z) ||
        !std::isfinite(q.intensity) || !std::isfinite(q.time_offset_s)) {
      fail(m.stamp, "non-finite value in point " + std::to_string(i));
    }
    putF32(p, q.x);
    putF32(p + 4, q.y);
    putF32(p + 8, q.z);
    putF32(p + 12, q.intensity);
    putF32(p + 16, q.time_offset_s);
    putU16(p + 20, q.ring);
    p += kPointBytes;
  }
  file_.write(bytes_.data(), bytes_.size());
}

}  // namespace vilog::dataset::detail
