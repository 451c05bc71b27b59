#ifndef WHEELCHAIR_LOCALIZATION_ROS_TRANSFORM_LOOKUP_H
#define WHEELCHAIR_LOCALIZATION_ROS_TRANSFORM_LOOKUP_H

#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Geometry>
#include <ros/time.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

namespace wheelchair_localization
{
namespace ros_interface
{

// tf2 lookups as Eigen transforms. Equal frames short-circuit, and /tf is
// only subscribed to once a lookup between different frames is first needed
// (or listen() is called): a node whose sensors all report in base_link never
// deserialises the tf traffic, its own broadcasts included. The listener runs
// on the global callback queue, not a thread of its own. A lookup at the
// message's time that fails falls back to the latest transform, as
// robot_localization does, so a static mount published once still works.
class TransformLookup
{
public:
  explicit TransformLookup(double timeout_s) : timeout_(timeout_s) {}

  void listen();
  void clear() { buffer_.clear(); }

  // target_from_source: maps coordinates in `source` into `target`.
  bool lookup(const std::string& target, const std::string& source, const ros::Time& time,
              Eigen::Isometry3d& target_from_source);

  std::uint64_t failures() const { return failures_; }

private:
  tf2_ros::Buffer buffer_;
  std::unique_ptr<tf2_ros::TransformListener> listener_;
  ros::Duration timeout_;
  std::uint64_t failures_ = 0;
};

// tf2 rejects frame ids with a leading slash; ROS 1 messages still carry them.
std::string stripLeadingSlash(const std::string& frame_id);

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_TRANSFORM_LOOKUP_H
