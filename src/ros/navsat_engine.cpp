#include "wheelchair_localization/ros/navsat_engine.h"

#include <cmath>
#include <utility>

#include <tf2_eigen/tf2_eigen.h>

namespace wheelchair_localization
{
namespace ros_interface
{

namespace
{
// A fix without a covariance still carries a position; fuse it as a consumer receiver's (5 m).
constexpr double kUnknownFixVariance_m2 = 25.0;
// Orientation from a GPS fix is unknown, not zero.
constexpr double kUnobservedVariance = 1e6;

double yawOf(const Eigen::Quaterniond& q)
{
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

navsat::GeoPoint geoPointOf(const sensor_msgs::NavSatFix& fix)
{
  navsat::GeoPoint point;
  point.latitude_deg = fix.latitude;
  point.longitude_deg = fix.longitude;
  point.altitude_m = fix.altitude;
  return point;
}

Eigen::Isometry3d poseOf(const nav_msgs::Odometry& odometry)
{
  Eigen::Isometry3d pose;
  tf2::fromMsg(odometry.pose.pose, pose);
  return pose;
}
}  // namespace

NavSatEngine::NavSatEngine(const NavSatParameters& parameters, std::shared_ptr<TransformLookup> transforms)
  : parameters_(parameters)
  , transforms_(transforms ? std::move(transforms) : std::make_shared<TransformLookup>())
{
  start_time_ = ros::Time::now();
  if (parameters_.has_datum)
  {
    // The datum is where the base stands with the given ENU yaw, at the world origin.
    navsat::GeoPoint datum;
    datum.latitude_deg = parameters_.datum_latitude_deg;
    datum.longitude_deg = parameters_.datum_longitude_deg;
    setDatum(datum, Eigen::Isometry3d::Identity(), parameters_.datum_yaw_rad, Eigen::Vector3d::Zero(), start_time_);
  }
}

void NavSatEngine::onImu(const sensor_msgs::Imu& imu)
{
  if (!needsImu())
  {
    return;
  }
  if (imu.orientation_covariance[0] == -1.0)
  {
    return;  // the IMU says it has no orientation
  }
  Eigen::Quaterniond enu_from_imu;
  tf2::fromMsg(imu.orientation, enu_from_imu);
  if (!std::isfinite(enu_from_imu.norm()) || enu_from_imu.norm() < 1e-6)
  {
    return;
  }
  enu_from_imu.normalize();
  // The IMU's orientation is of its own frame; the chair's heading is base_link's.
  Eigen::Isometry3d base_from_imu = Eigen::Isometry3d::Identity();
  const std::string imu_frame = stripLeadingSlash(imu.header.frame_id);
  if (!imu_frame.empty() && !transforms_->lookup(base_frame_, imu_frame, imu.header.stamp, base_from_imu))
  {
    ROS_WARN_THROTTLE(10.0, "navsat_transform: no transform %s -> %s yet; IMU heading not used", base_frame_.c_str(),
                      imu_frame.c_str());
    return;
  }
  const Eigen::Quaterniond enu_from_base = enu_from_imu * Eigen::Quaterniond(base_from_imu.rotation()).inverse();
  imu_yaw_enu_rad_ = yawOf(enu_from_base) + parameters_.magnetic_declination_rad + parameters_.yaw_offset_rad;
  have_imu_yaw_ = true;
}

void NavSatEngine::onOdometry(const nav_msgs::Odometry& odometry)
{
  odometry_ = odometry;
  world_frame_ = stripLeadingSlash(odometry.header.frame_id);
  if (!odometry.child_frame_id.empty())
  {
    base_frame_ = stripLeadingSlash(odometry.child_frame_id);
  }
  have_odometry_ = true;
  new_odometry_ = true;
}

void NavSatEngine::onFix(const sensor_msgs::NavSatFix& fix)
{
  ++fixes_;
  if (fix.status.status < sensor_msgs::NavSatStatus::STATUS_FIX)
  {
    ++rejected_no_fix_;
    return;
  }
  if (!navsat::isValid(geoPointOf(fix)))
  {
    ++rejected_invalid_;
    ROS_WARN_THROTTLE(10.0, "navsat_transform: fix with an invalid position rejected");
    return;
  }
  latest_fix_ = fix;
  new_fix_ = true;
}

void NavSatEngine::cycle(NavSatOutput& output)
{
  output.has_gps_odometry = output.has_filtered_gps = false;
  if (new_fix_)
  {
    new_fix_ = false;
    if (transform_.hasDatum() || tryDatum(latest_fix_))
    {
      gpsOdometry(latest_fix_, output.gps_odometry);
      output.has_gps_odometry = true;
      ++published_;
    }
  }
  if (new_odometry_ && parameters_.publish_filtered_gps && transform_.hasDatum())
  {
    filteredGps(output.filtered_gps);
    output.has_filtered_gps = true;
  }
  new_odometry_ = false;
}

bool NavSatEngine::setDatum(double latitude_deg, double longitude_deg, double altitude_m,
                            const geometry_msgs::Quaternion& orientation_message)
{
  navsat::GeoPoint datum;
  datum.latitude_deg = latitude_deg;
  datum.longitude_deg = longitude_deg;
  datum.altitude_m = altitude_m;
  Eigen::Quaterniond orientation;
  tf2::fromMsg(orientation_message, orientation);
  if (!navsat::isValid(datum) || !(orientation.norm() > 1e-6))
  {
    ROS_ERROR("navsat_transform: datum service: invalid latitude/longitude or orientation");
    return false;
  }
  setDatum(datum, Eigen::Isometry3d::Identity(), yawOf(orientation.normalized()), Eigen::Vector3d::Zero(),
           ros::Time::now());
  return true;
}

bool NavSatEngine::takeUtmTransform(geometry_msgs::TransformStamped& transform)
{
  if (!utm_transform_pending_)
  {
    return false;
  }
  utm_transform_pending_ = false;
  transform = utm_transform_;
  return true;
}

Eigen::Vector3d NavSatEngine::antennaOffset(const std::string& gps_frame, const ros::Time& stamp)
{
  Eigen::Isometry3d base_from_gps = Eigen::Isometry3d::Identity();
  const std::string frame = stripLeadingSlash(gps_frame);
  if (frame.empty() || frame == base_frame_)
  {
    return Eigen::Vector3d::Zero();
  }
  if (!transforms_->lookup(base_frame_, frame, stamp, base_from_gps))
  {
    ROS_WARN_THROTTLE(10.0, "navsat_transform: no transform %s -> %s; antenna taken to be at %s", base_frame_.c_str(),
                      frame.c_str(), base_frame_.c_str());
    return Eigen::Vector3d::Zero();
  }
  return base_from_gps.translation();
}

bool NavSatEngine::tryDatum(const sensor_msgs::NavSatFix& fix)
{
  if (parameters_.wait_for_datum || !have_odometry_ || (!have_imu_yaw_ && !parameters_.use_odometry_yaw) ||
      (ros::Time::now() - start_time_).toSec() < parameters_.delay_s)
  {
    return false;
  }
  const Eigen::Isometry3d world_from_base = poseOf(odometry_);
  const double yaw_enu = parameters_.use_odometry_yaw
                             ? yawOf(Eigen::Quaterniond(world_from_base.rotation())) +
                                   parameters_.magnetic_declination_rad + parameters_.yaw_offset_rad
                             : imu_yaw_enu_rad_;
  setDatum(geoPointOf(fix), world_from_base, yaw_enu, antennaOffset(fix.header.frame_id, fix.header.stamp),
           fix.header.stamp);
  return true;
}

void NavSatEngine::setDatum(const navsat::GeoPoint& fix, const Eigen::Isometry3d& world_from_base, double yaw_enu_rad,
                            const Eigen::Vector3d& antenna_in_base_m, const ros::Time& stamp)
{
  transform_.setDatum(fix, world_from_base, yaw_enu_rad, antenna_in_base_m);
  ROS_INFO("navsat_transform: datum %.8f, %.8f (UTM zone %d%s), heading %.1f deg ENU", fix.latitude_deg,
           fix.longitude_deg, transform_.datumUtm().zone, transform_.datumUtm().north ? "N" : "S",
           yaw_enu_rad * 180.0 / M_PI);
  if (parameters_.broadcast_utm_transform)
  {
    geometry_msgs::TransformStamped message;
    if (parameters_.broadcast_utm_transform_as_parent_frame)
    {
      message = tf2::eigenToTransform(transform_.utmFromWorld());
      message.header.frame_id = parameters_.utm_frame;
      message.child_frame_id = world_frame_;
    }
    else
    {
      message = tf2::eigenToTransform(transform_.utmFromWorld().inverse());
      message.header.frame_id = world_frame_;
      message.child_frame_id = parameters_.utm_frame;
    }
    message.header.stamp = stamp;
    utm_transform_ = message;
    utm_transform_pending_ = true;
  }
}

void NavSatEngine::gpsOdometry(const sensor_msgs::NavSatFix& fix, nav_msgs::Odometry& message)
{
  const Eigen::Quaterniond base_rotation =
      have_odometry_ ? Eigen::Quaterniond(poseOf(odometry_).rotation()) : Eigen::Quaterniond::Identity();
  Eigen::Vector3d position =
      transform_.baseInWorld(geoPointOf(fix), base_rotation, antennaOffset(fix.header.frame_id, fix.header.stamp));
  if (parameters_.zero_altitude)
  {
    position.z() = 0.0;
  }
  Eigen::Matrix3d enu_covariance;
  if (fix.position_covariance_type == sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN)
  {
    ++unknown_covariance_;
    enu_covariance = Eigen::Matrix3d::Identity() * kUnknownFixVariance_m2;
  }
  else
  {
    for (int i = 0; i < 9; ++i)
    {
      enu_covariance(i / 3, i % 3) = fix.position_covariance[i];
    }
  }
  const Eigen::Matrix3d covariance = transform_.covarianceInWorld(enu_covariance);
  message = nav_msgs::Odometry();
  message.header.stamp = fix.header.stamp;
  message.header.frame_id = world_frame_;
  message.child_frame_id = base_frame_;
  message.pose.pose.position.x = position.x();
  message.pose.pose.position.y = position.y();
  message.pose.pose.position.z = position.z();
  message.pose.pose.orientation.w = 1.0;
  for (int row = 0; row < 3; ++row)
  {
    for (int column = 0; column < 3; ++column)
    {
      message.pose.covariance[6 * row + column] = covariance(row, column);
    }
    message.pose.covariance[7 * (row + 3)] = kUnobservedVariance;
  }
}

void NavSatEngine::filteredGps(sensor_msgs::NavSatFix& message)
{
  const Eigen::Isometry3d world_from_base = poseOf(odometry_);
  const navsat::GeoPoint point =
      transform_.antennaFix(world_from_base, antennaOffset(latest_fix_.header.frame_id, odometry_.header.stamp));
  message = sensor_msgs::NavSatFix();
  message.header.stamp = odometry_.header.stamp;
  message.header.frame_id = latest_fix_.header.frame_id.empty() ? base_frame_ : latest_fix_.header.frame_id;
  message.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  message.status.service = latest_fix_.status.service;
  message.latitude = point.latitude_deg;
  message.longitude = point.longitude_deg;
  message.altitude = parameters_.zero_altitude ? 0.0 : point.altitude_m;
  Eigen::Matrix3d world_covariance;
  for (int i = 0; i < 9; ++i)
  {
    world_covariance(i / 3, i % 3) = odometry_.pose.covariance[6 * (i / 3) + (i % 3)];
  }
  const Eigen::Matrix3d enu_rotation = transform_.worldFromEnu().linear().transpose();
  const Eigen::Matrix3d enu_covariance = enu_rotation * world_covariance * enu_rotation.transpose();
  for (int i = 0; i < 9; ++i)
  {
    message.position_covariance[i] = enu_covariance(i / 3, i % 3);
  }
  message.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_KNOWN;
}

void NavSatEngine::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) const
{
  if (!transform_.hasDatum())
  {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   parameters_.wait_for_datum ? "waiting for the datum service" : "waiting for fix, odometry and IMU");
  }
  else
  {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "transforming fixes");
    status.add("datum latitude", transform_.datum().latitude_deg);
    status.add("datum longitude", transform_.datum().longitude_deg);
  }
  status.add("fixes", fixes_);
  status.add("published", published_);
  status.add("rejected: no fix", rejected_no_fix_);
  status.add("rejected: invalid position", rejected_invalid_);
  status.add("fixes without covariance", unknown_covariance_);
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
