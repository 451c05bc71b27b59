#include "wheelchair_localization/navsat/navsat_transform.h"

#include <cmath>
#include <stdexcept>

namespace wheelchair_localization
{
namespace navsat
{

namespace
{
// The yaw of a rotation (Z-Y-X Euler), and the same rotation with its yaw replaced.
double yawOf(const Eigen::Quaterniond& q)
{
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

Eigen::Quaterniond withYaw(const Eigen::Quaterniond& q, double yaw_rad)
{
  const Eigen::Quaterniond level_from_body =
      Eigen::Quaterniond(Eigen::AngleAxisd(-yawOf(q), Eigen::Vector3d::UnitZ())) * q;
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ())) * level_from_body;
}
}  // namespace

void NavSatTransform::setDatum(const GeoPoint& antenna_fix, const Eigen::Isometry3d& world_from_base,
                               double base_yaw_enu_rad, const Eigen::Vector3d& antenna_in_base_m)
{
  if (!isValid(antenna_fix) || !std::isfinite(base_yaw_enu_rad))
  {
    throw std::invalid_argument("datum needs a valid fix and a finite heading");
  }
  plane_.reset(new LocalTangentPlane(antenna_fix));
  datum_utm_ = toUtm(antenna_fix);
  // The chair in ENU at the datum: same roll and pitch as in the world frame, the IMU's heading,
  // and its base where the mount offset puts it relative to the antenna at the ENU origin.
  const Eigen::Quaterniond enu_rotation = withYaw(Eigen::Quaterniond(world_from_base.rotation()), base_yaw_enu_rad);
  Eigen::Isometry3d enu_from_base = Eigen::Isometry3d::Identity();
  enu_from_base.linear() = enu_rotation.toRotationMatrix();
  enu_from_base.translation() = -(enu_rotation * antenna_in_base_m);
  world_from_enu_ = world_from_base * enu_from_base.inverse();
}

const GeoPoint& NavSatTransform::datum() const
{
  if (!plane_)
  {
    throw std::logic_error("no datum yet");
  }
  return plane_->origin();
}

Eigen::Vector3d NavSatTransform::toWorld(const GeoPoint& point) const
{
  return world_from_enu_ * plane_->toEnu(point);
}

GeoPoint NavSatTransform::toGeodetic(const Eigen::Vector3d& world_point_m) const
{
  return plane_->toGeodetic(world_from_enu_.inverse() * world_point_m);
}

Eigen::Vector3d NavSatTransform::baseInWorld(const GeoPoint& antenna_fix,
                                             const Eigen::Quaterniond& world_from_base_rotation,
                                             const Eigen::Vector3d& antenna_in_base_m) const
{
  return toWorld(antenna_fix) - world_from_base_rotation * antenna_in_base_m;
}

GeoPoint NavSatTransform::antennaFix(const Eigen::Isometry3d& world_from_base,
                                     const Eigen::Vector3d& antenna_in_base_m) const
{
  return toGeodetic(world_from_base * antenna_in_base_m);
}

Eigen::Matrix3d NavSatTransform::covarianceInWorld(const Eigen::Matrix3d& enu_covariance) const
{
  const Eigen::Matrix3d rotation = world_from_enu_.linear();
  return rotation * enu_covariance * rotation.transpose();
}

Eigen::Isometry3d NavSatTransform::utmFromWorld() const
{
  // Grid north lies `convergence` clockwise of true north, so a direction's
  // angle from grid east is its angle from true east plus the convergence.
  Eigen::Isometry3d utm_from_enu = Eigen::Isometry3d::Identity();
  utm_from_enu.linear() = Eigen::AngleAxisd(datum_utm_.convergence_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  utm_from_enu.translation() = Eigen::Vector3d(datum_utm_.easting_m, datum_utm_.northing_m, datum_utm_.altitude_m);
  return utm_from_enu * world_from_enu_.inverse();
}

}  // namespace navsat
}  // namespace wheelchair_localization
