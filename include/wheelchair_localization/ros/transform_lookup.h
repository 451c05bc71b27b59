#ifndef WHEELCHAIR_LOCALIZATION_ROS_TRANSFORM_LOOKUP_H
#define WHEELCHAIR_LOCALIZATION_ROS_TRANSFORM_LOOKUP_H

#include <cstdint>
#include <string>

#include <Eigen/Geometry>
#include <ros/time.h>
#include <tf2_ros/buffer.h>

namespace wheelchair_localization
{
namespace ros_interface
{

// tf2 lookups as Eigen transforms. Equal frames short-circuit (the common
// case of sensors that report in base_link costs no lookup at all). A lookup
// at the message's time that fails falls back to the latest transform, as
// robot_localization does, so a static mount published once still works.
class TransformLookup
{
public:
  TransformLookup(const tf2_ros::Buffer& buffer, double timeout_s) : buffer_(buffer), timeout_(timeout_s) {}

  // target_from_source: maps coordinates in `source` into `target`.
  bool lookup(const std::string& target, const std::string& source, const ros::Time& time,
              Eigen::Isometry3d& target_from_source);

  std::uint64_t failures() const { return failures_; }

private:
  const tf2_ros::Buffer& buffer_;
  ros::Duration timeout_;
  std::uint64_t failures_ = 0;
};

// tf2 rejects frame ids with a leading slash; ROS 1 messages still carry them.
std::string stripLeadingSlash(const std::string& frame_id);

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_TRANSFORM_LOOKUP_H
