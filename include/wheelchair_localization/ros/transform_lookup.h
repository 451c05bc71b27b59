#ifndef WHEELCHAIR_LOCALIZATION_ROS_TRANSFORM_LOOKUP_H
#define WHEELCHAIR_LOCALIZATION_ROS_TRANSFORM_LOOKUP_H

#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Geometry>
#include <ros/callback_queue.h>
#include <ros/time.h>
#include <geometry_msgs/TransformStamped.h>
#include <ros/message_event.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/buffer.h>
#include <topic_tools/shape_shifter.h>

namespace wheelchair_localization
{
namespace ros_interface
{

// tf2 lookups as Eigen transforms. Equal frames short-circuit. The listener
// (/tf and /tf_static) must exist from start-up, as robot_localization's does:
// a static mount published once without latching (a bag written by a conversion
// script) is gone by the time a first lookup would subscribe. It runs on the
// given callback queue (the global one by default), not a thread of its own,
// so a lookup cannot wait for a transform to arrive (the thread that would
// receive it is the one waiting): a measurement waits in its SensorSubscriber
// instead. A lookup at the message's time that fails falls back to the latest
// transform, as robot_localization does, so a static mount published once works.
//
// The listener is our own, not tf2_ros's: it receives /tf untyped (ShapeShifter,
// the bytes only) and skips the node's own broadcasts, which tf2_ros's would
// deserialise and insert for every cycle (bench/replay: a sixth of a do-nothing
// node's cost); the node hands its own transforms to addOwn() instead, so the
// buffer still holds every transform the node could look up. Everything from
// other publishers, and all of /tf_static, is deserialised and kept.
class TransformLookup
{
public:
  // Subscribes to /tf and /tf_static, its callbacks on `queue` (null: the global queue). Call it at
  // start-up; without it the buffer holds only what insert() and addOwn() put there.
  void listen(ros::CallbackQueue* queue = nullptr);
  // Transforms from elsewhere (a bag read without a master: the offline runner), as if received.
  void insert(const tf2_msgs::TFMessage& message, bool is_static, const std::string& publisher);
  void clear() { buffer_.clear(); }
  // A transform this node broadcasts, into the buffer directly (its copy on /tf is skipped).
  void addOwn(const geometry_msgs::TransformStamped& transform);

  // target_from_source: maps coordinates in `source` into `target`.
  bool lookup(const std::string& target, const std::string& source, const ros::Time& time,
              Eigen::Isometry3d& target_from_source);

  std::uint64_t failures() const { return failures_; }  // lookups that found no transform
  std::uint64_t ownMessagesSkipped() const { return own_skipped_; }

private:
  void onTransforms(const ros::MessageEvent<topic_tools::ShapeShifter const>& event, bool is_static);
  void noteTime();  // a jump back in ROS time clears the buffer, as tf2_ros does

  tf2_ros::Buffer buffer_;
  ros::Subscriber tf_subscriber_;
  ros::Subscriber tf_static_subscriber_;
  std::string own_name_;
  ros::Time last_update_;  // ROS time of the last message: a jump back clears the buffer, as tf2_ros does
  bool listening_ = false;
  std::uint64_t failures_ = 0;
  std::uint64_t own_skipped_ = 0;
};

// What navsat_transform_node reports at start-up for a non-zero transform_timeout (ekf_node honours
// it: a measurement waits for its transform, see SensorSubscriber).
extern const char* const kTransformTimeoutNotice;

// tf2 rejects frame ids with a leading slash; ROS 1 messages still carry them.
std::string stripLeadingSlash(const std::string& frame_id);

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_TRANSFORM_LOOKUP_H
