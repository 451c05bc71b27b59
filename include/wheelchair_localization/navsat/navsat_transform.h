// GPS fixes into the filter's world (map) frame, and back. ROS-free.
//
// At the datum the chair's pose is known twice: in the world frame (from the
// filter's odometry) and on the Earth (the antenna's fix, the heading from the
// IMU). The transform world_from_enu that makes the two agree fixes the map;
// it has only a yaw rotation, since both frames are level. Positions use the
// tangent plane at the datum (exact, no zone seams); UTM serves only the
// optional utm frame, held in the datum's zone.
#ifndef WHEELCHAIR_LOCALIZATION_NAVSAT_NAVSAT_TRANSFORM_H
#define WHEELCHAIR_LOCALIZATION_NAVSAT_NAVSAT_TRANSFORM_H

#include <memory>

#include <Eigen/Geometry>

#include "wheelchair_localization/navsat/geodetic_conversions.h"

namespace wheelchair_localization
{
namespace navsat
{

class NavSatTransform
{
public:
  // antenna_fix: the fix of the antenna; world_from_base: the chair's pose in the
  // world frame at that time; base_yaw_enu_rad: its heading in ENU (0 = east,
  // counter-clockwise); base_from_antenna: the antenna's mount (gps_link).
  void setDatum(const GeoPoint& antenna_fix, const Eigen::Isometry3d& world_from_base, double base_yaw_enu_rad,
                const Eigen::Vector3d& antenna_in_base_m);
  bool hasDatum() const { return plane_ != nullptr; }
  void clearDatum() { plane_.reset(); }

  // Where base_link is in the world frame, given a fix of the antenna and the
  // chair's current orientation in the world frame (to take off the mount offset).
  Eigen::Vector3d baseInWorld(const GeoPoint& antenna_fix, const Eigen::Quaterniond& world_from_base_rotation,
                              const Eigen::Vector3d& antenna_in_base_m) const;
  // The antenna's geodetic position for a base pose in the world frame (gps/filtered).
  GeoPoint antennaFix(const Eigen::Isometry3d& world_from_base, const Eigen::Vector3d& antenna_in_base_m) const;

  // A point's world coordinates and back (the fromLL / toLL services).
  Eigen::Vector3d toWorld(const GeoPoint& point) const;
  GeoPoint toGeodetic(const Eigen::Vector3d& world_point_m) const;

  // ENU covariance (a fix's position covariance) rotated into the world frame.
  Eigen::Matrix3d covarianceInWorld(const Eigen::Matrix3d& enu_covariance) const;

  const Eigen::Isometry3d& worldFromEnu() const { return world_from_enu_; }
  // utm_from_world, in the datum's zone: a rigid approximation of the grid
  // near the datum (the grid's scale, within 0.1% of 1, is left out).
  Eigen::Isometry3d utmFromWorld() const;
  const UtmPoint& datumUtm() const { return datum_utm_; }
  const GeoPoint& datum() const;

private:
  std::unique_ptr<LocalTangentPlane> plane_;
  Eigen::Isometry3d world_from_enu_ = Eigen::Isometry3d::Identity();
  UtmPoint datum_utm_;
};

}  // namespace navsat
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_NAVSAT_NAVSAT_TRANSFORM_H
