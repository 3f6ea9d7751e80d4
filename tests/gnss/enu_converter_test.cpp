// EnuConverter against GeographicLib directly, against a hand-computed small offset, and the
// first_fix origin.
#include "enu_converter.h"

#include <gtest/gtest.h>

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>

namespace vilog::gnss {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(EnuConverter, MatchesGeographicLibLocalCartesian) {
  const GeodeticPoint origin{30.528, 114.356, 20.0};
  EnuConverter converter(origin);
  GeographicLib::LocalCartesian reference(origin.lat_deg, origin.lon_deg, origin.h_m);
  const GeodeticPoint points[] = {
      {30.53, 114.36, 25.0}, {30.5, 114.3, -3.0}, {30.528, 114.356, 20.0}};
  for (const GeodeticPoint& point : points) {
    double x, y, z;
    reference.Forward(point.lat_deg, point.lon_deg, point.h_m, x, y, z);
    const Eigen::Vector3d p = converter.toEnu(point);
    EXPECT_NEAR(p.x(), x, 1e-9);
    EXPECT_NEAR(p.y(), y, 1e-9);
    EXPECT_NEAR(p.z(), z, 1e-9);
    const GeodeticPoint back = converter.toGeodetic(p);
    EXPECT_NEAR(back.lat_deg, point.lat_deg, 1e-11);
    EXPECT_NEAR(back.lon_deg, point.lon_deg, 1e-11);
    EXPECT_NEAR(back.h_m, point.h_m, 1e-6);
  }
}

// A small offset by hand: on the WGS-84 ellipsoid the meridian radius of curvature is
// M = a(1−e²)/(1−e² sin²φ)^{3/2} and the prime-vertical one N = a/(1−e² sin²φ)^{1/2};
// Δnorth ≈ (M + h) Δφ, Δeast ≈ (N + h) cos φ Δλ for small Δ (error ~ metres × 1e-6 here).
TEST(EnuConverter, SmallOffsetByHand) {
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2 - f);
  const double lat = 30.528, lon = 114.356, h = 20.0;
  const double phi = lat * kPi / 180.0;
  const double w = std::sqrt(1 - e2 * std::sin(phi) * std::sin(phi));
  const double M = a * (1 - e2) / (w * w * w), N = a / w;
  const double dlat = 1e-4, dlon = 2e-4;  // degrees: ~11 m north, ~19 m east
  EnuConverter converter(GeodeticPoint{lat, lon, h});
  const Eigen::Vector3d p = converter.toEnu(GeodeticPoint{lat + dlat, lon + dlon, h + 1.5});
  EXPECT_NEAR(p.x(), (N + h) * std::cos(phi) * dlon * kPi / 180.0, 2e-3);
  EXPECT_NEAR(p.y(), (M + h) * dlat * kPi / 180.0, 2e-3);
  // Up: the height difference less the drop of the tangent plane, ~d²/(2R) ≈ 4e-5 m.
  EXPECT_NEAR(p.z(), 1.5, 1e-4);
}

TEST(EnuConverter, FirstFixBecomesTheOrigin) {
  EnuConverter converter;
  EXPECT_FALSE(converter.hasOrigin());
  const GeodeticPoint first{48.1, 11.5, 500.0};
  const Eigen::Vector3d p0 = converter.toEnu(first);
  ASSERT_TRUE(converter.hasOrigin());
  EXPECT_NEAR(p0.norm(), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(converter.origin()->lat_deg, 48.1);
  // A second point is relative to the first, not re-centred.
  const Eigen::Vector3d p1 = converter.toEnu(GeodeticPoint{48.1001, 11.5, 500.0});
  EXPECT_NEAR(p1.x(), 0.0, 1e-6);
  EXPECT_NEAR(p1.y(), 11.12, 0.02);
  EXPECT_DOUBLE_EQ(converter.origin()->lat_deg, 48.1);
}

TEST(EnuConverter, Validity) {
  EXPECT_TRUE(EnuConverter::isValid({30.0, 114.0, 10.0}));
  EXPECT_FALSE(EnuConverter::isValid({std::nan(""), 114.0, 10.0}));
  EXPECT_FALSE(EnuConverter::isValid({30.0, INFINITY, 10.0}));
  EXPECT_FALSE(EnuConverter::isValid({91.0, 114.0, 10.0}));
  EXPECT_FALSE(EnuConverter::isValid({30.0, 181.0, 10.0}));
}

}  // namespace
}  // namespace vilog::gnss
