#include "wheelchair_localization/ros/transform_lookup.h"

#include <boost/bind/bind.hpp>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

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

void TransformLookup::listen(ros::CallbackQueue* queue)
{
  if (listening_)
  {
    return;
  }
  listening_ = true;
  own_name_ = ros::this_node::getName();
  ros::NodeHandle nh;
  nh.setCallbackQueue(queue);  // null: the global queue
  // tf2_ros's listener's queue sizes; /tf_static's publishers latch, so each new one delivers at once. The
  // callbacks take the message event (a plain message pointer would come without its connection header).
  using Event = const ros::MessageEvent<topic_tools::ShapeShifter const>&;
  const boost::function<void(Event)> on_tf =
      boost::bind(&TransformLookup::onTransforms, this, boost::placeholders::_1, false);
  const boost::function<void(Event)> on_tf_static =
      boost::bind(&TransformLookup::onTransforms, this, boost::placeholders::_1, true);
  tf_subscriber_ = nh.subscribe<topic_tools::ShapeShifter, Event>("/tf", 100, on_tf);
  tf_static_subscriber_ = nh.subscribe<topic_tools::ShapeShifter, Event>("/tf_static", 100, on_tf_static);
}

void TransformLookup::addOwn(const geometry_msgs::TransformStamped& transform)
{
  buffer_.setTransform(transform, own_name_, false);
}

void TransformLookup::onTransforms(const ros::MessageEvent<topic_tools::ShapeShifter const>& event, bool is_static)
{
  // A message from this process comes through roscpp's intraprocess link, which has no connection header
  // (TCPROS always has one, with a callerid). Every node of the process puts its own transforms into this
  // buffer (addOwn; in filter_host the nodes share one), so such a message is in it already.
  const boost::shared_ptr<ros::M_string>& header = event.getConnectionHeaderPtr();
  const bool own = !header || header->find("callerid") == header->end() || event.getPublisherName() == own_name_;
  const std::string& publisher = own ? own_name_ : event.getPublisherName();
  if (!is_static && own)
  {
    ++own_skipped_;  // already in the buffer (addOwn)
    noteTime();
    return;
  }
  tf2_msgs::TFMessage::ConstPtr message;
  try
  {
    message = event.getConstMessage()->instantiate<tf2_msgs::TFMessage>();
  }
  catch (const topic_tools::ShapeShifterException& error)
  {
    ROS_WARN_STREAM_THROTTLE(5.0, (is_static ? "/tf_static" : "/tf")
                                      << " from " << publisher << " is not a tf2_msgs/TFMessage: " << error.what());
    return;
  }
  insert(*message, is_static, publisher);
}

void TransformLookup::noteTime()
{
  const ros::Time now = ros::Time::now();
  if (now < last_update_)
  {
    ROS_WARN_STREAM("Detected jump back in time of " << (last_update_ - now).toSec() << "s. Clearing TF buffer.");
    buffer_.clear();
  }
  last_update_ = now;
}

void TransformLookup::insert(const tf2_msgs::TFMessage& message, bool is_static, const std::string& publisher)
{
  noteTime();
  for (const geometry_msgs::TransformStamped& transform : message.transforms)
  {
    try
    {
      buffer_.setTransform(transform, publisher, is_static);
    }
    catch (const tf2::TransformException& error)
    {
      ROS_WARN_STREAM_THROTTLE(5.0, "transform from " << publisher << " not kept: " << error.what());
    }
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
  try
  {
    target_from_source = tf2::transformToEigen(buffer_.lookupTransform(target, source, time));
    return true;
  }
  catch (const tf2::TransformException&)
  {}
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
