#pragma once
#include <Eigen/Core>
#include <GeographicLib/LocalCartesian.hpp>
#include <optional>

#include "vilog/world_frame.h"

namespace vilog::gnss {

using vilog::GeodeticPoint;  // the SDK's (vilog/world_frame.h): the world frame's origin too

/// Geodetic → local east-north-up, the world frame w (DESIGN.md, conventions), with
/// GeographicLib's LocalCartesian on the WGS-84 ellipsoid. The origin is either given up front
/// or taken from the first point converted (`origin: first_fix`): that point is then ENU (0,0,0).
class EnuConverter {
 public:
  /// No origin yet: the first toEnu() sets it.
  EnuConverter() = default;
  /// A fixed origin.
  explicit EnuConverter(const GeodeticPoint& origin);

  /// Whether the origin is set (configured, or a first point was converted).
  bool hasOrigin() const { return origin_.has_value(); }
  /// The origin, when set.
  const std::optional<GeodeticPoint>& origin() const { return origin_; }

  /// The ENU coordinates (m) of `point`; sets the origin to `point` when there is none yet.
  /// The caller checks that the point is finite and in range (isValid()).
  Eigen::Vector3d toEnu(const GeodeticPoint& point);

  /// The geodetic point of ENU coordinates (the origin must be set).
  GeodeticPoint toGeodetic(const Eigen::Vector3d& p_enu) const;

  /// Finite, |lat| <= 90, |lon| <= 180 (GeographicLib also accepts wrapped longitudes, but a
  /// receiver never reports them).
  static bool isValid(const GeodeticPoint& point);

 private:
  std::optional<GeodeticPoint> origin_;
  // Constructed with the origin only: GeographicLib's constructors touch its WGS-84 singleton,
  // which pins libGeographicLib (it holds STB_GNU_UNIQUE symbols); a plugin that is only created
  // and destroyed (the conformance kit's unload cycles) must not.
  std::optional<GeographicLib::LocalCartesian> local_;
};

}  // namespace vilog::gnss
