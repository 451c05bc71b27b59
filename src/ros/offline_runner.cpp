#include "wheelchair_localization/ros/offline_runner.h"

#include <cmath>

#include <rosbag/view.h>
#include <rosgraph_msgs/Clock.h>
#include <tf2_msgs/TFMessage.h>

namespace wheelchair_localization
{
namespace ros_interface
{
namespace
{

// The clock of a bag that carries none: rosbag play's ticks.
class BagClock
{
public:
  explicit BagClock(double clock_hz) : period_(1.0 / clock_hz) {}
  // The ticks due up to (and at) a message stamped `time`, in order.
  template <typename Tick>
  void advanceTo(const ros::Time& time, Tick tick)
  {
    if (last_.isZero())
    {
      last_ = time;
      tick(time);
      return;
    }
    while (last_ + period_ < time)
    {
      last_ += period_;
      tick(last_);
    }
    if (time > last_)
    {
      last_ = time;
      tick(time);
    }
  }

private:
  ros::Duration period_;
  ros::Time last_;
};

}  // namespace

OfflineRunner::OfflineRunner(const EkfNodeParameters& parameters, const OfflineOptions& options)
  : options_(options), engine_(parameters), schedule_(ros::Duration(1.0 / parameters.frequency_hz))
{
  engine_.setEnabled(!parameters.disabled_at_startup);
  for (auto& sensor : engine_.sensors())
  {
    sensors_by_topic_[resolve(sensor->parameters().topic)].push_back(sensor.get());
  }
  odometry_topic_ = resolve("odometry/filtered");
  acceleration_topic_ = resolve("accel/filtered");
  set_pose_topic_ = resolve("set_pose");
}

std::string OfflineRunner::resolve(const std::string& topic) const
{
  if (!topic.empty() && topic[0] == '/')
  {
    return topic;
  }
  const std::string& ns = options_.node_namespace;
  return ns.empty() || ns == "/" ? "/" + topic : (ns.back() == '/' ? ns + topic : ns + "/" + topic);
}

void OfflineRunner::tick(const ros::Time& now, rosbag::Bag& output)
{
  ros::Time::setNow(now);
  if (!schedule_.due(now))
  {
    return;
  }
  engine_.cycle(now, schedule_.lastCycle(), output_);
  schedule_.ran(now);
  ++summary_.cycles;
  if (output_.has_odometry)
  {
    output.write(odometry_topic_, now, output_.odometry);
    ++summary_.odometry_written;
  }
  if (output_.has_acceleration)
  {
    output.write(acceleration_topic_, now, output_.acceleration);
  }
  if (output_.has_transform)
  {
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(output_.transform);
    output.write("/tf", now, tf);
  }
}

void OfflineRunner::deliver(const rosbag::MessageInstance& message)
{
  const std::string& topic = message.getTopic();
  if (topic == "/tf" || topic == "/tf_static")
  {
    const tf2_msgs::TFMessage::ConstPtr tf = message.instantiate<tf2_msgs::TFMessage>();
    if (tf)
    {
      engine_.transforms().insert(*tf, topic == "/tf_static", message.getCallerId());
    }
    return;
  }
  if (topic == set_pose_topic_)
  {
    const auto pose = message.instantiate<geometry_msgs::PoseWithCovarianceStamped>();
    if (pose)
    {
      engine_.applyPose(*pose);
    }
    return;
  }
  const auto found = sensors_by_topic_.find(topic);
  if (found == sensors_by_topic_.end())
  {
    return;
  }
  for (SensorSubscriber* sensor : found->second)
  {
    bool delivered = false;
    switch (sensor->parameters().type)
    {
      case SensorType::kOdometry:
        if (const auto m = message.instantiate<nav_msgs::Odometry>())
        {
          sensor->onOdometry(m);
          delivered = true;
        }
        break;
      case SensorType::kImu:
        if (const auto m = message.instantiate<sensor_msgs::Imu>())
        {
          sensor->onImu(m);
          delivered = true;
        }
        break;
      case SensorType::kPose:
        if (const auto m = message.instantiate<geometry_msgs::PoseWithCovarianceStamped>())
        {
          sensor->onPose(m);
          delivered = true;
        }
        break;
      case SensorType::kTwist:
        if (const auto m = message.instantiate<geometry_msgs::TwistWithCovarianceStamped>())
        {
          sensor->onTwist(m);
          delivered = true;
        }
        break;
    }
    if (delivered)
    {
      ++summary_.messages_to_sensors;
    }
    else
    {
      ++summary_.messages_of_wrong_type;
      ROS_WARN_STREAM_ONCE("ekf_offline: " << topic << " carries " << message.getDataType() << ", not what "
                                           << sensor->parameters().name << " reads: not fused");
    }
  }
}

OfflineSummary OfflineRunner::run(const std::string& input_bag, const std::string& output_bag)
{
  rosbag::Bag input(input_bag, rosbag::bagmode::Read);
  rosbag::Bag output(output_bag, rosbag::bagmode::Write);
  rosbag::View view(input);
  bool has_clock = false;
  for (const rosbag::ConnectionInfo* connection : view.getConnections())
  {
    has_clock = has_clock || connection->topic == "/clock";
  }
  ros::Time::setNow(ros::Time());  // simulated time, not started until the first tick
  BagClock bag_clock(options_.clock_hz);
  for (const rosbag::MessageInstance& message : view)
  {
    ++summary_.messages_read;
    if (has_clock)
    {
      if (message.getTopic() == "/clock")
      {
        if (const auto clock = message.instantiate<rosgraph_msgs::Clock>())
        {
          tick(clock->clock, output);
        }
        continue;
      }
    }
    else
    {
      bag_clock.advanceTo(message.getTime(), [&](const ros::Time& now) { tick(now, output); });
    }
    deliver(message);
  }
  output.close();
  return summary_;
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
