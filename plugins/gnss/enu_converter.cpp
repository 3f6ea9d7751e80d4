#include "enu_converter.h"

#include <cmath>

namespace vilog::gnss {

EnuConverter::EnuConverter(const GeodeticPoint& origin) : origin_(origin) {
  local_.emplace(origin.lat_deg, origin.lon_deg, origin.h_m);
}

Eigen::Vector3d EnuConverter::toEnu(const GeodeticPoint& point) {
  if (!origin_) {
    origin_ = point;
    local_.emplace(point.lat_deg, point.lon_deg, point.h_m);
  }
  Eigen::Vector3d p_enu;
  local_->Forward(point.lat_deg, point.lon_deg, point.h_m, p_enu.x(), p_enu.y(), p_enu.z());
  return p_enu;
}

GeodeticPoint EnuConverter::toGeodetic(const Eigen::Vector3d& p_enu) const {
  GeodeticPoint point;
  local_->Reverse(p_enu.x(), p_enu.y(), p_enu.z(), point.lat_deg, point.lon_deg, point.h_m);
  return point;
}

bool EnuConverter::isValid(const GeodeticPoint& point) {
  return std::isfinite(point.lat_deg) && std::isfinite(point.lon_deg) && std::isfinite(point.h_m) &&
         std::abs(point.lat_deg) <= 90.0 && std::abs(point.lon_deg) <= 180.0;
}

}  // namespace vilog::gnss
