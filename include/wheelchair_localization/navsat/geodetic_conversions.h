// Geodetic <-> local conversions over GeographicLib (no projection math of our
// own): a local tangent plane (ENU) at the datum for the map frame, and UTM
// with the zone held at the datum's, so a route that crosses a zone boundary
// stays in one continuous grid. ROS-free.
#ifndef WHEELCHAIR_LOCALIZATION_NAVSAT_GEODETIC_CONVERSIONS_H
#define WHEELCHAIR_LOCALIZATION_NAVSAT_GEODETIC_CONVERSIONS_H

#include <Eigen/Core>
#include <GeographicLib/LocalCartesian.hpp>

namespace wheelchair_localization
{
namespace navsat
{

struct GeoPoint
{
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double altitude_m = 0.0;  // above the WGS84 ellipsoid (NavSatFix's altitude)
};

struct UtmPoint
{
  double easting_m = 0.0;
  double northing_m = 0.0;
  double altitude_m = 0.0;
  int zone = 0;  // 1..60, 0 for the polar UPS
  bool north = true;
  double convergence_rad = 0.0;  // bearing of grid north clockwise from true north
  double scale = 1.0;
};

// True for a finite latitude in [-90, 90] and longitude in [-180, 180].
bool isValid(const GeoPoint& point);

// UTM in the standard zone, or in `zone` when given (>= 0) even outside it.
UtmPoint toUtm(const GeoPoint& point, int zone = -1);
GeoPoint fromUtm(const UtmPoint& point);

// East-north-up coordinates in the tangent plane at an origin.
class LocalTangentPlane
{
public:
  explicit LocalTangentPlane(const GeoPoint& origin);
  Eigen::Vector3d toEnu(const GeoPoint& point) const;
  GeoPoint toGeodetic(const Eigen::Vector3d& enu_m) const;
  const GeoPoint& origin() const { return origin_; }

private:
  GeoPoint origin_;
  GeographicLib::LocalCartesian plane_;
};

}  // namespace navsat
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_NAVSAT_GEODETIC_CONVERSIONS_H
