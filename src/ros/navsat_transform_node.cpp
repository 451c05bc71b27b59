#include "wheelchair_localization/ros/navsat_transform_node.h"

#include <cmath>

#include <geometry_msgs/TransformStamped.h>
#include <tf2_eigen/tf2_eigen.h>

#include "wheelchair_localization/ros/parameter_reading.h"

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

NavSatTransformNode::NavSatTransformNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh,
                                         const NavSatParameters& parameters)
  : parameters_(parameters)
{
  start_time_ = ros::Time::now();
  imu_subscriber_ = nh.subscribe("imu/data", 10, &NavSatTransformNode::onImu, this);
  fix_subscriber_ = nh.subscribe("gps/fix", 10, &NavSatTransformNode::onFix, this);
  odometry_subscriber_ = nh.subscribe("odometry/filtered", 10, &NavSatTransformNode::onOdometry, this);
  gps_odometry_publisher_ = nh.advertise<nav_msgs::Odometry>("odometry/gps", 10);
  if (parameters_.publish_filtered_gps)
  {
    filtered_gps_publisher_ = nh.advertise<sensor_msgs::NavSatFix>("gps/filtered", 10);
  }
  datum_service_ = private_nh.advertiseService("datum", &NavSatTransformNode::onSetDatum, this);
  from_ll_service_ = private_nh.advertiseService("fromLL", &NavSatTransformNode::onFromLL, this);
  to_ll_service_ = private_nh.advertiseService("toLL", &NavSatTransformNode::onToLL, this);
  timer_ = nh.createTimer(ros::Duration(1.0 / parameters_.frequency_hz), &NavSatTransformNode::onTimer, this);
  updater_.setHardwareID("navsat_transform");
  updater_.add("navsat_transform", this, &NavSatTransformNode::diagnose);
  transforms_.listen();
  if (parameters_.has_datum)
  {
    // The datum is where the base stands with the given ENU yaw, at the world origin.
    navsat::GeoPoint datum;
    datum.latitude_deg = parameters_.datum_latitude_deg;
    datum.longitude_deg = parameters_.datum_longitude_deg;
    setDatum(datum, Eigen::Isometry3d::Identity(), parameters_.datum_yaw_rad, Eigen::Vector3d::Zero(), start_time_);
  }
}

void NavSatTransformNode::onImu(const sensor_msgs::Imu::ConstPtr& imu)
{
  if (imu->orientation_covariance[0] == -1.0)
  {
    return;  // the IMU says it has no orientation
  }
  Eigen::Quaterniond enu_from_imu;
  tf2::fromMsg(imu->orientation, enu_from_imu);
  if (!std::isfinite(enu_from_imu.norm()) || enu_from_imu.norm() < 1e-6)
  {
    return;
  }
  enu_from_imu.normalize();
  // The IMU's orientation is of its own frame; the chair's heading is base_link's.
  Eigen::Isometry3d base_from_imu = Eigen::Isometry3d::Identity();
  const std::string imu_frame = stripLeadingSlash(imu->header.frame_id);
  if (!imu_frame.empty() && !transforms_.lookup(base_frame_, imu_frame, imu->header.stamp, base_from_imu))
  {
    ROS_WARN_THROTTLE(10.0, "navsat_transform: no transform %s -> %s yet; IMU heading not used",
                      base_frame_.c_str(), imu_frame.c_str());
    return;
  }
  const Eigen::Quaterniond enu_from_base = enu_from_imu * Eigen::Quaterniond(base_from_imu.rotation()).inverse();
  imu_yaw_enu_rad_ = yawOf(enu_from_base) + parameters_.magnetic_declination_rad + parameters_.yaw_offset_rad;
  have_imu_yaw_ = true;
}

void NavSatTransformNode::onOdometry(const nav_msgs::Odometry::ConstPtr& odometry)
{
  odometry_ = *odometry;
  world_frame_ = stripLeadingSlash(odometry->header.frame_id);
  if (!odometry->child_frame_id.empty())
  {
    base_frame_ = stripLeadingSlash(odometry->child_frame_id);
  }
  have_odometry_ = true;
  new_odometry_ = true;
}

void NavSatTransformNode::onFix(const sensor_msgs::NavSatFix::ConstPtr& fix)
{
  ++fixes_;
  if (fix->status.status < sensor_msgs::NavSatStatus::STATUS_FIX)
  {
    ++rejected_no_fix_;
    return;
  }
  if (!navsat::isValid(geoPointOf(*fix)))
  {
    ++rejected_invalid_;
    ROS_WARN_THROTTLE(10.0, "navsat_transform: fix with an invalid position rejected");
    return;
  }
  latest_fix_ = *fix;
  new_fix_ = true;
}

void NavSatTransformNode::onTimer(const ros::TimerEvent&)
{
  if (new_fix_)
  {
    new_fix_ = false;
    if (transform_.hasDatum() || tryDatum(latest_fix_))
    {
      publishGpsOdometry(latest_fix_);
    }
  }
  if (new_odometry_ && parameters_.publish_filtered_gps && transform_.hasDatum())
  {
    publishFilteredGps();
  }
  new_odometry_ = false;
  updater_.update();
}

Eigen::Vector3d NavSatTransformNode::antennaOffset(const std::string& gps_frame, const ros::Time& stamp)
{
  Eigen::Isometry3d base_from_gps = Eigen::Isometry3d::Identity();
  const std::string frame = stripLeadingSlash(gps_frame);
  if (frame.empty() || frame == base_frame_)
  {
    return Eigen::Vector3d::Zero();
  }
  if (!transforms_.lookup(base_frame_, frame, stamp, base_from_gps))
  {
    ROS_WARN_THROTTLE(10.0, "navsat_transform: no transform %s -> %s; antenna taken to be at %s",
                      base_frame_.c_str(), frame.c_str(), base_frame_.c_str());
    return Eigen::Vector3d::Zero();
  }
  return base_from_gps.translation();
}

bool NavSatTransformNode::tryDatum(const sensor_msgs::NavSatFix& fix)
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

void NavSatTransformNode::setDatum(const navsat::GeoPoint& fix, const Eigen::Isometry3d& world_from_base,
                                   double yaw_enu_rad, const Eigen::Vector3d& antenna_in_base_m, const ros::Time& stamp)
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
    static_broadcaster_.sendTransform(message);
  }
}

void NavSatTransformNode::publishGpsOdometry(const sensor_msgs::NavSatFix& fix)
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
  nav_msgs::Odometry message;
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
  gps_odometry_publisher_.publish(message);
  ++published_;
}

void NavSatTransformNode::publishFilteredGps()
{
  const Eigen::Isometry3d world_from_base = poseOf(odometry_);
  const navsat::GeoPoint point = transform_.antennaFix(
      world_from_base, antennaOffset(latest_fix_.header.frame_id, odometry_.header.stamp));
  sensor_msgs::NavSatFix message;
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
  filtered_gps_publisher_.publish(message);
}

bool NavSatTransformNode::onSetDatum(SetDatum::Request& request, SetDatum::Response&)
{
  navsat::GeoPoint datum;
  datum.latitude_deg = request.latitude;
  datum.longitude_deg = request.longitude;
  datum.altitude_m = request.altitude;
  Eigen::Quaterniond orientation;
  tf2::fromMsg(request.orientation, orientation);
  if (!navsat::isValid(datum) || !(orientation.norm() > 1e-6))
  {
    ROS_ERROR("navsat_transform: datum service: invalid latitude/longitude or orientation");
    return false;
  }
  setDatum(datum, Eigen::Isometry3d::Identity(), yawOf(orientation.normalized()), Eigen::Vector3d::Zero(),
           ros::Time::now());
  return true;
}

bool NavSatTransformNode::onFromLL(FromLL::Request& request, FromLL::Response& response)
{
  navsat::GeoPoint point;
  point.latitude_deg = request.latitude;
  point.longitude_deg = request.longitude;
  point.altitude_m = request.altitude;
  if (!transform_.hasDatum() || !navsat::isValid(point))
  {
    return false;
  }
  const Eigen::Vector3d world = transform_.toWorld(point);
  response.map_point.x = world.x();
  response.map_point.y = world.y();
  response.map_point.z = parameters_.zero_altitude ? 0.0 : world.z();
  return true;
}

bool NavSatTransformNode::onToLL(ToLL::Request& request, ToLL::Response& response)
{
  const Eigen::Vector3d world(request.map_point.x, request.map_point.y, request.map_point.z);
  if (!transform_.hasDatum() || !world.allFinite())
  {
    return false;
  }
  const navsat::GeoPoint point = transform_.toGeodetic(world);
  response.latitude = point.latitude_deg;
  response.longitude = point.longitude_deg;
  response.altitude = point.altitude_m;
  return true;
}

void NavSatTransformNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status)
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

namespace wheelchair_localization
{
namespace ros_interface
{

int runNavSatTransformNode(int argc, char** argv)
{
  ros::init(argc, argv, "navsat_transform_node");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  NavSatParameters parameters;
  try
  {
    parameters = loadNavSatParameters(RosParameterSource(private_nh));
  }
  catch (const ParameterError& error)
  {
    ROS_FATAL_STREAM("navsat_transform_node: " << error.what());
    return 2;
  }
  if (parameters.transform_timeout_s > 0.0)
  {
    ROS_WARN_STREAM("navsat_transform_node: " << kTransformTimeoutNotice);
  }
  NavSatTransformNode node(nh, private_nh, parameters);
  ros::spin();
  return 0;
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
