// One configured input of ekf_node (odomN, imuN, poseN, twistN): subscribes, looks up its message's
// transform, and hands the message's values as plain readings to the ROS-free conversion
// (conversion/sensor_readings.h), whose measurements it passes on.
//
// A message whose transform is not (yet) known waits, without blocking the loop:
// it is tried again at every filter cycle until transform_timeout has passed
// (and at least once), and only then dropped, counted and reported with its
// frame pair. A static mount published once in the same moment as the first
// messages that need it (a bag's unlatched /tf_static) is found that way; a
// sensor's later messages wait behind it, so each sensor stays in time order.
#ifndef WHEELCHAIR_LOCALIZATION_ROS_SENSOR_SUBSCRIBER_H
#define WHEELCHAIR_LOCALIZATION_ROS_SENSOR_SUBSCRIBER_H

#include <cstdint>
#include <deque>
#include <functional>
#include <string>

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TwistWithCovarianceStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>

#include "wheelchair_localization/filter/ekf.h"
#include "wheelchair_localization/ros/ekf_parameters.h"
#include "wheelchair_localization/conversion/measurement_conversion.h"
#include "wheelchair_localization/conversion/sensor_readings.h"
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

  // transform_timeout_s: how long (ROS time) a message may wait for its transform.
  SensorSubscriber(const SensorParameters& sensor, int sensor_id, const FrameNames& frames, double gravity_mps2,
                   double transform_timeout_s, TransformLookup& transforms, const filter::Ekf& ekf, Sink sink);

  // Subscribes the on*() entry point of this sensor's type to its topic (the offline runner calls them
  // directly instead).
  ros::Subscriber subscribe(ros::NodeHandle& nh);

  const SensorParameters& parameters() const { return sensor_; }
  std::uint64_t messages() const { return messages_; }
  std::uint64_t dropped_no_transform() const { return dropped_no_transform_; }
  // "source -> target" of the last message dropped for a missing transform ("" if none).
  const std::string& missingTransform() const { return missing_transform_; }
  std::size_t waitingForTransform() const { return waiting_.size(); }
  // Once per filter cycle, before fusing: tries the waiting messages again, drops those past their time.
  void retryWaiting(const ros::Time& now);
  // Seconds since the last message (in ROS time); infinite before the first.
  double secondsSinceLastMessage(const ros::Time& now) const;
  // Forgets relative/differential baselines and waiting messages (after a reset or set_pose).
  void reset()
  {
    pose_state_.reset();
    waiting_.clear();
  }

  // The messages' entry points.
  void onOdometry(const nav_msgs::Odometry::ConstPtr& message);
  void onImu(const sensor_msgs::Imu::ConstPtr& message);
  void onPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& message);
  void onTwist(const geometry_msgs::TwistWithCovarianceStamped::ConstPtr& message);

private:
  // A message's conversion, run when its transforms are known; false (having sunk nothing) if one is missing.
  using Conversion = std::function<bool()>;
  struct Waiting
  {
    ros::Time received;
    Conversion convert;
  };

  double stampSeconds(const ros::Time& stamp);
  // Converts now, or queues the message to wait for its transform (F: bool(), as Conversion;
  // a template, so that the usual case, converted at once, allocates nothing).
  template <typename F>
  void convertOrWait(F convert);
  bool lookup(const std::string& target, const std::string& frame_id, const ros::Time& stamp,
              Eigen::Isometry3d& target_from_source);
  // Looks up target <- header.frame_id at the header's stamp and hands it to `use` (void(const
  // Eigen::Isometry3d&)); false, having called nothing, when the transform is missing.
  template <typename Use>
  bool withTransform(const std::string& target, const std_msgs::Header& header, Use use);
  void dropWaiting(const ros::Time& now);
  bool convertOdometry(const nav_msgs::Odometry& message, double time_s);
  bool convertImu(const sensor_msgs::Imu& message, double time_s);
  void handlePose(double time_s, const Eigen::Isometry3d& world_from_frame,
                  const geometry_msgs::PoseWithCovariance& pose);
  void handleTwist(double time_s, const Eigen::Isometry3d& base_from_sensor,
                   const geometry_msgs::TwistWithCovariance& twist);
  bool wantsAny(int first, int count) const;

  SensorParameters sensor_;
  FrameNames frames_;
  ros::Duration transform_timeout_;
  TransformLookup& transforms_;
  const filter::Ekf& ekf_;
  Sink sink_;
  conversion::SensorConversionOptions options_;
  conversion::PoseSensorState pose_state_;
  std::uint64_t messages_ = 0;
  std::uint64_t dropped_no_transform_ = 0;
  ros::Time last_message_time_;
  std::deque<Waiting> waiting_;
  std::string missing_transform_;    // of the last failed lookup
  ros::WallTime last_drop_warning_;  // drops are logged at most every kDropWarningInterval
};

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_SENSOR_SUBSCRIBER_H
