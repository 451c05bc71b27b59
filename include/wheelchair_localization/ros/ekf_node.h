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
#include "wheelchair_localization/filter/fusion_scheduler.h"
#include "wheelchair_localization/ros/ekf_diagnostics.h"
#include "wheelchair_localization/ros/ekf_parameters.h"
#include "wheelchair_localization/ros/network_thread_cycles.h"
#include "wheelchair_localization/ros/sensor_subscriber.h"
#include "wheelchair_localization/ros/transform_lookup.h"

namespace wheelchair_localization
{
namespace ros_interface
{

class EkfNode
{
public:
  EkfNode(ros::NodeHandle& nh, const EkfNodeParameters& parameters);

  // Runs the filter until shutdown, in roscpp's network thread (NetworkThreadCycles).
  void spin();

private:
  void cycle(const ros::Time& now, const ros::Time& previous_cycle);
  // reset_on_time_jump: reset; otherwise the estimate is kept and restamped to now.
  void onTimeJumpedBack(const ros::Time& now, const ros::Time& previous_cycle);
  // Logs when the wheelchair model starts or stops degrading for a silent sensor.
  void reportChairFallbacks(const ros::Time& now);
  void enqueue(const filter::Measurement& measurement);
  void publish(const ros::Time& now);
  void publishTransform(const filter::StateVector& state, const ros::Time& stamp);
  void applyPose(const geometry_msgs::PoseWithCovarianceStamped& pose);
  void onSetPoseTopic(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& pose);
  bool onSetPose(SetPose::Request& request, SetPose::Response& response);
  bool onToggle(ToggleFilterProcessing::Request& request, ToggleFilterProcessing::Response& response);
  bool onEnable(std_srvs::Empty::Request& request, std_srvs::Empty::Response& response);
  void reset();

  EkfNodeParameters parameters_;
  filter::FusionScheduler scheduler_;
  std::unique_ptr<chair::ChairModel> chair_model_;  // only when a wheelchair option is on
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  NetworkThreadCycles cycles_;  // before everything that registers callbacks on its queue
  TransformLookup transforms_;
  std::vector<std::unique_ptr<SensorSubscriber>> sensors_;
  std::unique_ptr<EkfDiagnostics> diagnostics_;
  ros::Publisher odometry_publisher_;
  ros::Publisher acceleration_publisher_;
  ros::Subscriber set_pose_subscriber_;
  ros::ServiceServer set_pose_service_;
  ros::ServiceServer toggle_service_;
  ros::ServiceServer enable_service_;
  bool enabled_ = true;
  std::uint64_t last_published_revision_ = ~std::uint64_t(0);
  ros::Time last_transform_stamp_;
  bool chair_fallback_active_[3] = { false, false, false };  // IMU, wheel odometry, GPS silent
};

// Loads parameters, reports the ignored ones, runs the node; returns the exit code.
int runEkfNode(int argc, char** argv);

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_EKF_NODE_H
