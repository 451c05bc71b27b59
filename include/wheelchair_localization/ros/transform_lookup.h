#ifndef WHEELCHAIR_LOCALIZATION_ROS_TRANSFORM_LOOKUP_H
#define WHEELCHAIR_LOCALIZATION_ROS_TRANSFORM_LOOKUP_H

#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Geometry>
#include <ros/callback_queue.h>
#include <ros/time.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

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
class TransformLookup
{
public:
  explicit TransformLookup(ros::CallbackQueue* queue = nullptr) : queue_(queue) {}

  void listen();
  void clear() { buffer_.clear(); }

  // target_from_source: maps coordinates in `source` into `target`.
  bool lookup(const std::string& target, const std::string& source, const ros::Time& time,
              Eigen::Isometry3d& target_from_source);

  std::uint64_t failures() const { return failures_; }  // lookups that found no transform

private:
  tf2_ros::Buffer buffer_;
  std::unique_ptr<tf2_ros::TransformListener> listener_;
  ros::CallbackQueue* queue_;
  std::uint64_t failures_ = 0;
};

// What navsat_transform_node reports at start-up for a non-zero transform_timeout (ekf_node honours
// it: a measurement waits for its transform, see SensorSubscriber).
extern const char* const kTransformTimeoutNotice;

// tf2 rejects frame ids with a leading slash; ROS 1 messages still carry them.
std::string stripLeadingSlash(const std::string& frame_id);

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_TRANSFORM_LOOKUP_H
