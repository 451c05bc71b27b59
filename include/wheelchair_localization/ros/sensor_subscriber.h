// One configured input of ekf_node (odomN, imuN, poseN, twistN): subscribes,
// brings each message into the state's frames and hands the measurements on.
#ifndef WHEELCHAIR_LOCALIZATION_ROS_SENSOR_SUBSCRIBER_H
#define WHEELCHAIR_LOCALIZATION_ROS_SENSOR_SUBSCRIBER_H

#include <cstdint>
#include <functional>
#include <string>

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TwistWithCovarianceStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>

#include "wheelchair_localization/filter/ekf.h"
#include "wheelchair_localization/ros/ekf_parameters.h"
#include "wheelchair_localization/ros/measurement_conversion.h"
#include "wheelchair_localization/ros/transform_lookup.h"

namespace wheelchair_localization
{
namespace ros_interface
{

struct FrameNames
{
  std::string world;
  std::string base_link;
};

class SensorSubscriber
{
public:
  using Sink = std::function<void(const filter::Measurement&)>;

  SensorSubscriber(ros::NodeHandle& nh, const SensorParameters& sensor, int sensor_id, const FrameNames& frames,
                   double gravity_mps2, TransformLookup& transforms, const filter::Ekf& ekf, Sink sink);

  const SensorParameters& parameters() const { return sensor_; }
  std::uint64_t messages() const { return messages_; }
  std::uint64_t dropped_no_transform() const { return dropped_no_transform_; }
  // Seconds since the last message (in ROS time); infinite before the first.
  double secondsSinceLastMessage(const ros::Time& now) const;
  // Forgets relative/differential baselines (after a reset or set_pose).
  void reset() { pose_state_.reset(); }

  // Also the entry points for replaying messages without a subscription.
  void onOdometry(const nav_msgs::Odometry::ConstPtr& message);
  void onImu(const sensor_msgs::Imu::ConstPtr& message);
  void onPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& message);
  void onTwist(const geometry_msgs::TwistWithCovarianceStamped::ConstPtr& message);

private:
  double stampSeconds(const ros::Time& stamp);
  void handlePose(double time_s, const ros::Time& stamp, const std::string& frame_id,
                  const geometry_msgs::PoseWithCovariance& pose);
  void handleTwist(double time_s, const ros::Time& stamp, const std::string& frame_id,
                   const geometry_msgs::TwistWithCovariance& twist);
  bool wantsAny(int first, int count) const;

  SensorParameters sensor_;
  int sensor_id_;
  FrameNames frames_;
  double gravity_mps2_;
  TransformLookup& transforms_;
  const filter::Ekf& ekf_;
  Sink sink_;
  ros::Subscriber subscriber_;
  PoseSensorState pose_state_;
  std::uint64_t messages_ = 0;
  std::uint64_t dropped_no_transform_ = 0;
  ros::Time last_message_time_;
};

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_SENSOR_SUBSCRIBER_H
