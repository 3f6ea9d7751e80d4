// The per-stream file layouts of data-set format version 1 (docs/dataset_format.md): CSV header
// lines, binary magics and record sizes, and the file names the writer gives each stream.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include "vilog/dataset/format.h"

namespace vilog::dataset::detail {

/// The exact first line of an IMU stream file.
inline constexpr const char* kImuCsvHeader = "stamp_ns,gx,gy,gz,ax,ay,az";

/// The exact first line of a GNSS stream file: cov_<row><col> of the ENU covariance, row-major.
inline constexpr const char* kGnssCsvHeader =
    "stamp_ns,lat_deg,lon_deg,h_m,status,"
    "cov_ee,cov_en,cov_eu,cov_ne,cov_nn,cov_nu,cov_ue,cov_un,cov_uu";

/// The first line of a ground-truth TUM file (a comment: TUM readers skip it).
inline constexpr const char* kTumHeader = "# timestamp_s tx ty tz qx qy qz qw";

/// Binary stream files start with a 16-byte header: 8 magic bytes, the uint32 format version and
/// the uint32 size of one item (a feature, an image byte, a LiDAR point), all little-endian.
inline constexpr std::size_t kBinaryHeaderBytes = 16;
inline constexpr char kFeaturesMagic[9] = "VILOGFTR";
inline constexpr char kImagesMagic[9] = "VILOGIMG";
inline constexpr char kPointCloudsMagic[9] = "VILOGPCL";

/// Features: a frame header {int64 stamp_ns, int32 width, int32 height, uint32 count} then count
/// items {uint64 id, float64 u, float64 v, float64 du, float64 dv}.
inline constexpr std::size_t kFrameHeaderBytes = 20;
inline constexpr std::size_t kFeatureBytes = 40;

/// Images: {int64 stamp_ns, int32 width, int32 height, int32 channels, int32 step,
/// uint64 bytes} then `bytes` (= step * height) bytes of pixels, row-major.
inline constexpr std::size_t kImageHeaderBytes = 32;

/// Point clouds: {int64 stamp_ns, uint32 count} then count packed points {float32 x, y, z,
/// intensity, time_offset_s, uint16 ring}.
inline constexpr std::size_t kCloudHeaderBytes = 12;
inline constexpr std::size_t kPointBytes = 22;

/// The magic of a binary payload, or nullptr for a CSV one.
inline const char* magicOf(StreamPayload payload) {
  switch (payload) {
    case StreamPayload::kFeatures: return kFeaturesMagic;
    case StreamPayload::kImages: return kImagesMagic;
    case StreamPayload::kPointClouds: return kPointCloudsMagic;
    default: return nullptr;
  }
}

/// The item size a binary header records for a payload.
inline std::uint32_t itemBytesOf(StreamPayload payload) {
  switch (payload) {
    case StreamPayload::kFeatures: return kFeatureBytes;
    case StreamPayload::kImages: return 1;
    case StreamPayload::kPointClouds: return kPointBytes;
    default: return 0;
  }
}

/// The file name the writer gives a stream: imu0.csv, gnss0.csv, lidar0.bin,
/// cam0.features.bin, cam0.images.bin.
inline std::string fileNameOf(const std::string& sensor, StreamPayload payload) {
  switch (payload) {
    case StreamPayload::kImu:
    case StreamPayload::kGnss: return sensor + ".csv";
    case StreamPayload::kFeatures: return sensor + ".features.bin";
    case StreamPayload::kImages: return sensor + ".images.bin";
    case StreamPayload::kPointClouds: return sensor + ".bin";
  }
  return sensor;
}

/// "an IMU sample", "a feature frame", ... for messages.
inline const char* recordNameOf(StreamPayload payload) {
  switch (payload) {
    case StreamPayload::kImu: return "IMU sample";
    case StreamPayload::kFeatures: return "feature frame";
    case StreamPayload::kImages: return "image";
    case StreamPayload::kPointClouds: return "point cloud";
    case StreamPayload::kGnss: return "GNSS fix";
  }
  return "record";
}

}  // namespace vilog::dataset::detail
