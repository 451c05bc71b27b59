#include "wheelchair_localization/navsat/geodetic_conversions.h"

#include <cmath>
#include <stdexcept>

#include <GeographicLib/UTMUPS.hpp>

namespace wheelchair_localization
{
namespace navsat
{

namespace
{
constexpr double kDegToRad = M_PI / 180.0;
}

bool isValid(const GeoPoint& point)
{
  return std::isfinite(point.latitude_deg) && std::isfinite(point.longitude_deg) && std::isfinite(point.altitude_m) &&
         std::abs(point.latitude_deg) <= 90.0 && std::abs(point.longitude_deg) <= 180.0;
}

UtmPoint toUtm(const GeoPoint& point, int zone)
{
  UtmPoint utm;
  const int set_zone = zone >= 0 ? zone : GeographicLib::UTMUPS::STANDARD;
  double gamma_deg = 0.0;
  GeographicLib::UTMUPS::Forward(point.latitude_deg, point.longitude_deg, utm.zone, utm.north, utm.easting_m,
                                 utm.northing_m, gamma_deg, utm.scale, set_zone);
  utm.altitude_m = point.altitude_m;
  utm.convergence_rad = gamma_deg * kDegToRad;
  return utm;
}

GeoPoint fromUtm(const UtmPoint& utm)
{
  GeoPoint point;
  GeographicLib::UTMUPS::Reverse(utm.zone, utm.north, utm.easting_m, utm.northing_m, point.latitude_deg,
                                 point.longitude_deg);
  point.altitude_m = utm.altitude_m;
  return point;
}

LocalTangentPlane::LocalTangentPlane(const GeoPoint& origin)
  : origin_(origin)
  , plane_(origin.latitude_deg, origin.longitude_deg, origin.altitude_m)
{
  if (!isValid(origin))
  {
    throw std::invalid_argument("local tangent plane origin is not a valid latitude/longitude");
  }
}

Eigen::Vector3d LocalTangentPlane::toEnu(const GeoPoint& point) const
{
  Eigen::Vector3d enu;
  plane_.Forward(point.latitude_deg, point.longitude_deg, point.altitude_m, enu.x(), enu.y(), enu.z());
  return enu;
}

GeoPoint LocalTangentPlane::toGeodetic(const Eigen::Vector3d& enu_m) const
{
  GeoPoint point;
  plane_.Reverse(enu_m.x(), enu_m.y(), enu_m.z(), point.latitude_deg, point.longitude_deg, point.altitude_m);
  return point;
}

}  // namespace navsat
}  // namespace wheelchair_localization
