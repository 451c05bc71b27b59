// Geodetic conversions and the GPS-to-map transform: known points, round trips,
// a UTM zone boundary, the antenna offset and the heading at the datum.
#include <cmath>

#include <gtest/gtest.h>

#include "wheelchair_localization/navsat/geodetic_conversions.h"
#include "wheelchair_localization/navsat/navsat_transform.h"

using wheelchair_localization::navsat::fromUtm;
using wheelchair_localization::navsat::GeoPoint;
using wheelchair_localization::navsat::isValid;
using wheelchair_localization::navsat::LocalTangentPlane;
using wheelchair_localization::navsat::NavSatTransform;
using wheelchair_localization::navsat::toUtm;
using wheelchair_localization::navsat::UtmPoint;

namespace
{
GeoPoint geo(double latitude_deg, double longitude_deg, double altitude_m = 0.0)
{
  GeoPoint point;
  point.latitude_deg = latitude_deg;
  point.longitude_deg = longitude_deg;
  point.altitude_m = altitude_m;
  return point;
}
}  // namespace

TEST(GeodeticConversions, CentralMeridianPointsHaveKnownUtmCoordinates)
{
  const UtmPoint equator = toUtm(geo(0.0, 3.0));
  EXPECT_EQ(equator.zone, 31);
  EXPECT_TRUE(equator.north);
  EXPECT_NEAR(equator.easting_m, 500000.0, 1e-6);
  EXPECT_NEAR(equator.northing_m, 0.0, 1e-6);
  EXPECT_NEAR(equator.scale, 0.9996, 1e-12);
  // On the central meridian the northing is 0.9996 x the meridian arc (WGS84, 45 deg: 4984944.378 m).
  const UtmPoint mid = toUtm(geo(45.0, 9.0));
  EXPECT_EQ(mid.zone, 32);
  EXPECT_NEAR(mid.easting_m, 500000.0, 1e-6);
  EXPECT_NEAR(mid.northing_m, 0.9996 * 4984944.378, 0.01);
  EXPECT_NEAR(mid.convergence_rad, 0.0, 1e-12);
  // Southern hemisphere: false northing 10,000 km.
  const UtmPoint south = toUtm(geo(-27.4975, 153.0137));
  EXPECT_EQ(south.zone, 56);
  EXPECT_FALSE(south.north);
  EXPECT_GT(south.northing_m, 6.9e6);
  EXPECT_LT(south.northing_m, 7.0e6);
}

TEST(GeodeticConversions, TangentPlaneDistancesMatchTheEllipsoid)
{
  const LocalTangentPlane plane(geo(0.0, 0.0));
  // A thousandth of a degree at the equator: the meridian radius a(1-e^2) and the equatorial radius a.
  const Eigen::Vector3d north = plane.toEnu(geo(0.001, 0.0));
  EXPECT_NEAR(north.y(), 6335439.327 * 0.001 * M_PI / 180.0, 1e-3);
  EXPECT_NEAR(north.x(), 0.0, 1e-9);
  const Eigen::Vector3d east = plane.toEnu(geo(0.0, 0.001));
  EXPECT_NEAR(east.x(), 6378137.0 * 0.001 * M_PI / 180.0, 1e-3);
  const Eigen::Vector3d up = plane.toEnu(geo(0.0, 0.0, 12.5));
  EXPECT_NEAR(up.z(), 12.5, 1e-9);
}

TEST(GeodeticConversions, RoundTripsAreExact)
{
  const GeoPoint points[] = { geo(-27.4975, 153.0137, 57.4), geo(52.2053, 0.1218, 15.0), geo(0.0001, -179.9999, 0.0),
                              geo(71.0, 25.7, 3.0) };
  const LocalTangentPlane plane(geo(-27.4975, 153.0137, 40.0));
  for (const GeoPoint& point : points)
  {
    const GeoPoint back = fromUtm(toUtm(point));
    EXPECT_NEAR(back.latitude_deg, point.latitude_deg, 1e-9);
    EXPECT_NEAR(back.longitude_deg, point.longitude_deg, 1e-9);
    if (std::abs(point.longitude_deg - 153.0) < 1.0)
    {
      const GeoPoint local = plane.toGeodetic(plane.toEnu(point));
      EXPECT_NEAR(local.latitude_deg, point.latitude_deg, 1e-10);
      EXPECT_NEAR(local.longitude_deg, point.longitude_deg, 1e-10);
      EXPECT_NEAR(local.altitude_m, point.altitude_m, 1e-6);
    }
  }
}

TEST(GeodeticConversions, RejectsInvalidPoints)
{
  EXPECT_FALSE(isValid(geo(NAN, 0.0)));
  EXPECT_FALSE(isValid(geo(91.0, 0.0)));
  EXPECT_FALSE(isValid(geo(0.0, 181.0)));
  EXPECT_FALSE(isValid(geo(0.0, 0.0, INFINITY)));
  EXPECT_TRUE(isValid(geo(-90.0, 180.0)));
  EXPECT_THROW(LocalTangentPlane(geo(NAN, 0.0)), std::invalid_argument);
}

TEST(GeodeticConversions, ZoneBoundaryStaysContinuousInTheDatumZone)
{
  // Zones 31 and 32 meet at 6 deg E. A route crossing it: the standard zone jumps by
  // hundreds of kilometres, the datum's zone (and the tangent plane) stay continuous.
  const GeoPoint west = geo(45.0, 5.9995);
  const GeoPoint east = geo(45.0, 6.0005);
  const double distance_m = 0.001 * M_PI / 180.0 * 6388838.29 * std::cos(45.0 * M_PI / 180.0);  // prime vertical
  const UtmPoint west_utm = toUtm(west);
  EXPECT_EQ(west_utm.zone, 31);
  EXPECT_EQ(toUtm(east).zone, 32);
  EXPECT_GT(std::abs(toUtm(east).easting_m - west_utm.easting_m), 1e5);
  const UtmPoint east_in_31 = toUtm(east, 31);
  EXPECT_EQ(east_in_31.zone, 31);
  EXPECT_NEAR(std::hypot(east_in_31.easting_m - west_utm.easting_m, east_in_31.northing_m - west_utm.northing_m),
              distance_m * west_utm.scale, 0.05);
  const GeoPoint back = fromUtm(east_in_31);
  EXPECT_NEAR(back.longitude_deg, 6.0005, 1e-9);

  NavSatTransform transform;
  transform.setDatum(west, Eigen::Isometry3d::Identity(), 0.0, Eigen::Vector3d::Zero());
  const Eigen::Vector3d across = transform.toWorld(east);
  EXPECT_NEAR(across.x(), distance_m, 0.05);
  EXPECT_NEAR(across.y(), 0.0, 0.05);
}

TEST(NavSatTransform, DatumHeadingAndAntennaOffsetPlaceTheBase)
{
  // Facing north at the datum, antenna on a mast 0.25 m behind and 1.1 m above base_link.
  const Eigen::Vector3d antenna(-0.25, 0.0, 1.1);
  const GeoPoint datum = geo(-27.4975, 153.0137, 20.0);
  NavSatTransform transform;
  transform.setDatum(datum, Eigen::Isometry3d::Identity(), M_PI / 2, antenna);
  ASSERT_TRUE(transform.hasDatum());
  // The datum fix itself puts the base at the world origin.
  EXPECT_LT(transform.baseInWorld(datum, Eigen::Quaterniond::Identity(), antenna).norm(), 1e-6);
  // Ten metres north, still facing north: ten metres along the world x axis.
  const LocalTangentPlane plane(datum);
  const GeoPoint ahead = plane.toGeodetic(Eigen::Vector3d(0.0, 10.0, 0.0));
  const Eigen::Vector3d base = transform.baseInWorld(ahead, Eigen::Quaterniond::Identity(), antenna);
  EXPECT_NEAR(base.x(), 10.0, 1e-6);
  EXPECT_NEAR(base.y(), 0.0, 1e-6);
  EXPECT_NEAR(base.z(), 0.0, 1e-6);
  // Turned to face west (world yaw +90 deg) at the same spot: the mast swings, the base does not move.
  const Eigen::Quaterniond turned(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  Eigen::Isometry3d world_from_base = Eigen::Isometry3d::Identity();
  world_from_base.linear() = turned.toRotationMatrix();
  world_from_base.translation() = Eigen::Vector3d(10.0, 0.0, 0.0);
  const GeoPoint swung = transform.antennaFix(world_from_base, antenna);
  const Eigen::Vector3d back = transform.baseInWorld(swung, turned, antenna);
  EXPECT_NEAR((back - world_from_base.translation()).norm(), 0.0, 1e-6);
  // North-south covariance becomes world x covariance.
  Eigen::Matrix3d enu_covariance = Eigen::Vector3d(1.0, 4.0, 9.0).asDiagonal();
  const Eigen::Matrix3d world_covariance = transform.covarianceInWorld(enu_covariance);
  EXPECT_NEAR(world_covariance(0, 0), 4.0, 1e-9);
  EXPECT_NEAR(world_covariance(1, 1), 1.0, 1e-9);
  EXPECT_NEAR(world_covariance(2, 2), 9.0, 1e-9);
}

TEST(NavSatTransform, DatumMidRouteKeepsTheWorldPoseAtTheFix)
{
  // The filter has already run: at the datum the chair is at (5, -3) facing world yaw 30 deg, ENU yaw 100 deg.
  const GeoPoint datum = geo(52.2053, 0.1218, 30.0);
  Eigen::Isometry3d world_from_base = Eigen::Isometry3d::Identity();
  world_from_base.linear() = Eigen::AngleAxisd(30.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  world_from_base.translation() = Eigen::Vector3d(5.0, -3.0, 0.0);
  NavSatTransform transform;
  transform.setDatum(datum, world_from_base, 100.0 * M_PI / 180.0, Eigen::Vector3d::Zero());
  EXPECT_NEAR((transform.toWorld(datum) - world_from_base.translation()).norm(), 0.0, 1e-6);
  // Driving 20 m straight ahead (ENU heading 100 deg) lands 20 m ahead along world yaw 30 deg.
  const LocalTangentPlane plane(datum);
  const double heading = 100.0 * M_PI / 180.0;
  const GeoPoint ahead = plane.toGeodetic(Eigen::Vector3d(20.0 * std::cos(heading), 20.0 * std::sin(heading), 0.0));
  const Eigen::Vector3d expected = world_from_base * Eigen::Vector3d(20.0, 0.0, 0.0);
  EXPECT_NEAR((transform.toWorld(ahead) - expected).norm(), 0.0, 1e-6);
  const GeoPoint round = transform.toGeodetic(transform.toWorld(ahead));
  EXPECT_NEAR(round.latitude_deg, ahead.latitude_deg, 1e-10);
  EXPECT_NEAR(round.longitude_deg, ahead.longitude_deg, 1e-10);
}

TEST(NavSatTransform, UtmFrameFollowsTheGridConvergence)
{
  // Far from the central meridian the grid is rotated from true north; the utm
  // transform must map a world direction to the grid direction GeographicLib gives.
  const GeoPoint datum = geo(45.0, 11.5);  // zone 32, 2.5 deg east of its central meridian
  NavSatTransform transform;
  transform.setDatum(datum, Eigen::Isometry3d::Identity(), 0.0, Eigen::Vector3d::Zero());
  EXPECT_GT(std::abs(transform.datumUtm().convergence_rad), 0.01);
  const LocalTangentPlane plane(datum);
  const GeoPoint north_point = plane.toGeodetic(Eigen::Vector3d(0.0, 500.0, 0.0));
  const UtmPoint direct = toUtm(north_point, transform.datumUtm().zone);
  const Eigen::Vector3d via = transform.utmFromWorld() * transform.toWorld(north_point);
  const double direct_angle = std::atan2(direct.northing_m - transform.datumUtm().northing_m,
                                         direct.easting_m - transform.datumUtm().easting_m);
  const double via_angle =
      std::atan2(via.y() - transform.datumUtm().northing_m, via.x() - transform.datumUtm().easting_m);
  EXPECT_NEAR(via_angle, direct_angle, 1e-5);
  EXPECT_NEAR(via.x(), direct.easting_m, 0.5);  // the grid's scale (0.9996..1.0004) is left out
  EXPECT_NEAR(via.y(), direct.northing_m, 0.5);
}
