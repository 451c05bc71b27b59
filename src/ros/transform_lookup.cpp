#include "wheelchair_localization/ros/transform_lookup.h"

#include <tf2_eigen/tf2_eigen.h>

namespace wheelchair_localization
{
namespace ros_interface
{

const char* const kTransformTimeoutNotice =
    "transform_timeout: accepted, but tf lookups do not wait (no tf thread); a lookup at a message's time "
    "that fails uses the latest transform";

std::string stripLeadingSlash(const std::string& frame_id)
{
  return !frame_id.empty() && frame_id[0] == '/' ? frame_id.substr(1) : frame_id;
}

void TransformLookup::listen()
{
  if (!listener_)
  {
    ros::NodeHandle nh;
    nh.setCallbackQueue(queue_);  // null: the global queue
    listener_.reset(new tf2_ros::TransformListener(buffer_, nh, false));
  }
}

bool TransformLookup::lookup(const std::string& target, const std::string& source, const ros::Time& time,
                             Eigen::Isometry3d& target_from_source)
{
  if (target == source)
  {
    target_from_source.setIdentity();
    return true;
  }
  listen();
  try
  {
    target_from_source = tf2::transformToEigen(buffer_.lookupTransform(target, source, time));
    return true;
  }
  catch (const tf2::TransformException&)
  {
  }
  try
  {
    target_from_source = tf2::transformToEigen(buffer_.lookupTransform(target, source, ros::Time(0)));
    return true;
  }
  catch (const tf2::TransformException&)
  {
    ++failures_;  // the caller decides whether to wait, drop or report
    return false;
  }
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
