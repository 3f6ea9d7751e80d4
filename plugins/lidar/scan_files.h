#pragma once
#include <string>

#include "vilog/measurements/point_cloud.h"

namespace vilog::lidar {

/// A KITTI velodyne `.bin` scan: little-endian float32 quadruples x y z reflectance in the
/// sensor frame (m). Ring and time_offset_s are 0 (the format has neither). Throws
/// std::runtime_error naming the file when it cannot be read or its size is not a multiple of
/// 16 bytes.
PointCloud readKittiBin(const std::string& path);

/// A PCD file (v0.7 / v0.6) with float32 fields x, y, z and optionally intensity, ring
/// (any unsigned/signed integer or float field of that name) and time (float); DATA ascii or
/// binary (binary_compressed is refused). Points with a non-finite coordinate are dropped.
/// Throws std::runtime_error naming the file and the offending header line otherwise.
PointCloud readPcd(const std::string& path);

}  // namespace vilog::lidar
