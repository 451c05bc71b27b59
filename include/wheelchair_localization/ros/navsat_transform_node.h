// navsat_transform_node: GPS fixes into map-frame odometry (robot_localization's
// node, parameters and topics), over the ROS-free navsat::NavSatTransform.
// Like ekf_node it runs, by default, in roscpp's network thread (cycle_loop.h):
// its inputs (odometry at the filter's rate, /tf) matter only at its cycles, so
// one wake-up per cycle reads them all, where a spinner woken per message and a
// timer thread cost more than the map filter the node feeds.
#ifndef WHEELCHAIR_LOCALIZATION_ROS_NAVSAT_TRANSFORM_NODE_H
#define WHEELCHAIR_LOCALIZATION_ROS_NAVSAT_TRANSFORM_NODE_H

#include <diagnostic_updater/diagnostic_updater.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include "wheelchair_localization/FromLL.h"
#include "wheelchair_localization/SetDatum.h"
#include "wheelchair_localization/ToLL.h"
#include "wheelchair_localization/ros/navsat_engine.h"
#include "wheelchair_localization/ros/cycle_loop.h"
#include "wheelchair_localization/ros/shared_by_process.h"

namespace wheelchair_localization
{
namespace ros_interface
{

class NavSatTransformNode
{
public:
  // Its callbacks and cycles run on `cycles` (spun by the caller), which must outlive it. shared: the tf
  // buffer it shares with the process' other nodes (filter_host; its own alone).
  NavSatTransformNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh, const NavSatParameters& parameters,
                      CycleLoop& cycles, const SharedByProcess& shared = SharedByProcess());

private:
  void onImu(const sensor_msgs::Imu::ConstPtr& imu);
  void onFix(const sensor_msgs::NavSatFix::ConstPtr& fix);
  void onOdometry(const nav_msgs::Odometry::ConstPtr& odometry);
  void cycle();
  void broadcastUtmTransform();
  bool onSetDatum(SetDatum::Request& request, SetDatum::Response&);
  bool onFromLL(FromLL::Request& request, FromLL::Response& response);
  bool onToLL(ToLL::Request& request, ToLL::Response& response);

  NavSatEngine engine_;
  NavSatOutput output_;
  ros::Subscriber imu_subscriber_, fix_subscriber_, odometry_subscriber_;
  ros::Publisher gps_odometry_publisher_, filtered_gps_publisher_;
  ros::ServiceServer datum_service_, from_ll_service_, to_ll_service_;
  tf2_ros::StaticTransformBroadcaster static_broadcaster_;
  diagnostic_updater::Updater updater_;
};

// Its parameters from private_nh's namespace (a ParameterError for a bad one), the notices reported.
NavSatParameters loadNavSatParametersReporting(const ros::NodeHandle& private_nh);

// init, load and validate the parameters (a bad one ends the node with exit code 2), spin.
int runNavSatTransformNode(int argc, char** argv);

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_NAVSAT_TRANSFORM_NODE_H
