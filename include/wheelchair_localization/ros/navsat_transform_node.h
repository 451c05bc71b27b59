// navsat_transform_node: GPS fixes into map-frame odometry (robot_localization's
// node, parameters and topics), over the ROS-free navsat::NavSatTransform.
#ifndef WHEELCHAIR_LOCALIZATION_ROS_NAVSAT_TRANSFORM_NODE_H
#define WHEELCHAIR_LOCALIZATION_ROS_NAVSAT_TRANSFORM_NODE_H

#include <cstdint>
#include <string>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include "wheelchair_localization/FromLL.h"
#include "wheelchair_localization/SetDatum.h"
#include "wheelchair_localization/ToLL.h"
#include "wheelchair_localization/navsat/navsat_transform.h"
#include "wheelchair_localization/ros/navsat_parameters.h"
#include "wheelchair_localization/ros/transform_lookup.h"

namespace wheelchair_localization
{
namespace ros_interface
{

class NavSatTransformNode
{
public:
  NavSatTransformNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh, const NavSatParameters& parameters);

private:
  void onImu(const sensor_msgs::Imu::ConstPtr& imu);
  void onFix(const sensor_msgs::NavSatFix::ConstPtr& fix);
  void onOdometry(const nav_msgs::Odometry::ConstPtr& odometry);
  void onTimer(const ros::TimerEvent&);
  bool onSetDatum(SetDatum::Request& request, SetDatum::Response&);
  bool onFromLL(FromLL::Request& request, FromLL::Response& response);
  bool onToLL(ToLL::Request& request, ToLL::Response& response);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  bool tryDatum(const sensor_msgs::NavSatFix& fix);
  void setDatum(const navsat::GeoPoint& fix, const Eigen::Isometry3d& world_from_base, double yaw_enu_rad,
                const Eigen::Vector3d& antenna_in_base_m, const ros::Time& stamp);
  void publishGpsOdometry(const sensor_msgs::NavSatFix& fix);
  void publishFilteredGps();
  Eigen::Vector3d antennaOffset(const std::string& gps_frame, const ros::Time& stamp);

  NavSatParameters parameters_;
  navsat::NavSatTransform transform_;
  TransformLookup transforms_;
  ros::Subscriber imu_subscriber_, fix_subscriber_, odometry_subscriber_;
  ros::Publisher gps_odometry_publisher_, filtered_gps_publisher_;
  ros::ServiceServer datum_service_, from_ll_service_, to_ll_service_;
  ros::Timer timer_;
  tf2_ros::StaticTransformBroadcaster static_broadcaster_;
  diagnostic_updater::Updater updater_;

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

  std::uint64_t fixes_ = 0, published_ = 0, rejected_no_fix_ = 0, rejected_invalid_ = 0,
                unknown_covariance_ = 0;
};

// init, load and validate the parameters (a bad one ends the node with exit code 2), spin.
int runNavSatTransformNode(int argc, char** argv);

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_NAVSAT_TRANSFORM_NODE_H
