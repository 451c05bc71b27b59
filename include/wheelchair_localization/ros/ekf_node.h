// ekf_node: robot_localization's ekf_localization_node interface around our
// ROS-free filter. This class only wires: parameters in, sensors to the
// scheduler, state out as topics and tf, services and diagnostics.
#ifndef WHEELCHAIR_LOCALIZATION_ROS_EKF_NODE_H
#define WHEELCHAIR_LOCALIZATION_ROS_EKF_NODE_H

#include <memory>
#include <vector>

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <ros/ros.h>
#include <std_srvs/Empty.h>
#include <tf2_ros/transform_broadcaster.h>

#include "wheelchair_localization/SetPose.h"
#include "wheelchair_localization/ToggleFilterProcessing.h"
#include "wheelchair_localization/ros/ekf_diagnostics.h"
#include "wheelchair_localization/ros/ekf_engine.h"
#include "wheelchair_localization/ros/ekf_parameters.h"
#include "wheelchair_localization/ros/cycle_loop.h"
#include "wheelchair_localization/ros/shared_by_process.h"

namespace wheelchair_localization
{
namespace ros_interface
{

class EkfNode
{
public:
  // nh: topics and services; private_nh: its private namespace (its diagnostics' name). Its callbacks
  // and cycles run on `cycles` (spun by the caller), which must outlive it.
  // shared: what it shares with the process' other nodes (filter_host; none alone). Throws
  // std::runtime_error when a service name is taken in this process (two filters in one filter_host).
  EkfNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh, const EkfNodeParameters& parameters, CycleLoop& cycles,
          const SharedByProcess& shared = SharedByProcess());

private:
  void cycle(const ros::Time& now, const ros::Time& previous_cycle);
  void onSetPoseTopic(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& pose);
  void onMagneticField(const sensor_msgs::MagneticField::ConstPtr& field) { engine_.onMagneticField(*field); }
  bool onSetPose(SetPose::Request& request, SetPose::Response& response);
  bool onToggle(ToggleFilterProcessing::Request& request, ToggleFilterProcessing::Response& response);
  bool onEnable(std_srvs::Empty::Request& request, std_srvs::Empty::Response& response);

  EkfEngine engine_;
  TransformBatch* transform_batch_;                                // the process' (filter_host), or null
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_broadcaster_;  // without a batch
  std::vector<ros::Subscriber> sensor_subscribers_;
  std::unique_ptr<EkfDiagnostics> diagnostics_;
  ros::Publisher odometry_publisher_;
  ros::Publisher acceleration_publisher_;
  ros::Subscriber set_pose_subscriber_;
  ros::Subscriber magnetic_field_subscriber_;
  ros::ServiceServer set_pose_service_;
  ros::ServiceServer toggle_service_;
  ros::ServiceServer enable_service_;
  CycleOutput output_;
};

// Its parameters from private_nh's namespace, the ignored ones reported (a ParameterError for a bad one).
EkfNodeParameters loadEkfNodeParametersReporting(const ros::NodeHandle& private_nh);

// Loads parameters, reports the ignored ones, runs the node; returns the exit code.
int runEkfNode(int argc, char** argv);

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_EKF_NODE_H
