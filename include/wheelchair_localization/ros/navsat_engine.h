// What navsat_transform_node computes, without its connections: the datum from
// the first good fix, the odometry and the IMU's heading, and each fix as
// map-frame odometry (robot_localization's navsat_transform). The node feeds it
// from subscriptions and its timer; the offline runner from a bag and its clock.
#ifndef WHEELCHAIR_LOCALIZATION_ROS_NAVSAT_ENGINE_H
#define WHEELCHAIR_LOCALIZATION_ROS_NAVSAT_ENGINE_H

#include <cstdint>
#include <memory>
#include <string>

#include <diagnostic_updater/DiagnosticStatusWrapper.h>
#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>

#include "wheelchair_localization/navsat/navsat_transform.h"
#include "wheelchair_localization/ros/navsat_parameters.h"
#include "wheelchair_localization/ros/transform_lookup.h"

namespace wheelchair_localization
{
namespace ros_interface
{

// What one timer cycle (or a datum being set) produced, each part only when its flag is set.
struct NavSatOutput
{
  bool has_gps_odometry = false;
  nav_msgs::Odometry gps_odometry;
  bool has_filtered_gps = false;
  sensor_msgs::NavSatFix filtered_gps;
};

class NavSatEngine
{
public:
  // Its start time (for `delay`) is ROS time now. transforms: the tf buffer, where nodes of one process
  // share one (null: the engine's own).
  explicit NavSatEngine(const NavSatParameters& parameters, std::shared_ptr<TransformLookup> transforms = nullptr);

  const NavSatParameters& parameters() const { return parameters_; }
  TransformLookup& transforms() { return *transforms_; }
  const navsat::NavSatTransform& transform() const { return transform_; }

  void onImu(const sensor_msgs::Imu& imu);
  // Whether the IMU's heading is still needed: only to set the datum, and not with use_odometry_yaw.
  // Once the datum is set its messages are not looked at (the node stops reading them: at 100 Hz and a
  // transform lookup each they cost more than the rest of the node).
  bool needsImu() const { return !transform_.hasDatum() && !parameters_.use_odometry_yaw; }
  void onFix(const sensor_msgs::NavSatFix& fix);
  void onOdometry(const nav_msgs::Odometry& odometry);
  // The timer's work: the latest fix transformed (setting the datum first if it can be set now).
  void cycle(NavSatOutput& output);
  // The datum service; false for an invalid position or orientation.
  bool setDatum(double latitude_deg, double longitude_deg, double altitude_m,
                const geometry_msgs::Quaternion& orientation);
  // The world <-> UTM transform of the datum set since the last call, when broadcast_utm_transform asks for it.
  bool takeUtmTransform(geometry_msgs::TransformStamped& transform);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) const;

private:
  bool tryDatum(const sensor_msgs::NavSatFix& fix);
  void setDatum(const navsat::GeoPoint& fix, const Eigen::Isometry3d& world_from_base, double yaw_enu_rad,
                const Eigen::Vector3d& antenna_in_base_m, const ros::Time& stamp);
  void gpsOdometry(const sensor_msgs::NavSatFix& fix, nav_msgs::Odometry& message);
  void filteredGps(sensor_msgs::NavSatFix& message);
  Eigen::Vector3d antennaOffset(const std::string& gps_frame, const ros::Time& stamp);

  NavSatParameters parameters_;
  navsat::NavSatTransform transform_;
  std::shared_ptr<TransformLookup> transforms_;  // shared by the nodes of one process (filter_host)
  ros::Time start_time_;
  std::string world_frame_ = "map";
  std::string base_frame_ = "base_link";
  bool have_odometry_ = false;
  nav_msgs::Odometry odometry_;
  bool new_odometry_ = false;
  bool have_imu_yaw_ = false;
  double imu_yaw_enu_rad_ = 0.0;
  sensor_msgs::NavSatFix latest_fix_;
  bool new_fix_ = false;
  bool utm_transform_pending_ = false;
  geometry_msgs::TransformStamped utm_transform_;

  std::uint64_t fixes_ = 0, published_ = 0, rejected_no_fix_ = 0, rejected_invalid_ = 0, unknown_covariance_ = 0;
};

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_NAVSAT_ENGINE_H
