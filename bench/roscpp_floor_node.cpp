// The baseline bench/replay measures ekf_node against: a node that receives the
// same sensor topics and publishes one nav_msgs/Odometry per cycle, as ekf_node
// does, but filters nothing. What it costs is what roscpp costs for that
// traffic, so ekf_node's figure over it shows what the filter adds.
//   _design:=conventional    callbacks on the global queue, served by
//                            ros::spin(); cycles from /clock (simulated time)
//                            or a ros::Timer: the usual roscpp node.
//   _design:=network_thread  ekf_node's own loop (NetworkThreadCycles).
//   _tf:=none|broadcast|listen  none (the default); broadcast odom -> base_link
//                            every cycle, as ekf_node does; listen: that and a tf
//                            listener from start-up on the node's queue, as
//                            ekf_node has (it receives its own broadcasts).
// Topics come from the same parameters as ekf_node's (odomN, imuN, poseN,
// twistN) and `frequency`, so it runs from an ekf_node configuration.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TwistWithCovarianceStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Imu.h>
#include <tf2_ros/transform_broadcaster.h>

#include "wheelchair_localization/ros/network_thread_cycles.h"
#include "wheelchair_localization/ros/transform_lookup.h"

namespace
{

using wheelchair_localization::ros_interface::NetworkThreadCycles;

class FloorNode
{
public:
  FloorNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh, ros::CallbackQueue* queue, double frequency_hz,
            const std::string& tf)
    : period_(1.0 / frequency_hz)
  {
    if (tf != "none")
    {
      broadcaster_.reset(new tf2_ros::TransformBroadcaster());
    }
    if (tf == "listen")
    {
      transforms_.listen(queue);
    }
    ros::NodeHandle sensor_nh(nh);
    sensor_nh.setCallbackQueue(queue);
    for (int i = 0; i < 10; ++i)
    {
      subscribe<nav_msgs::Odometry>(sensor_nh, private_nh, "odom", i);
      subscribe<sensor_msgs::Imu>(sensor_nh, private_nh, "imu", i);
      subscribe<geometry_msgs::PoseWithCovarianceStamped>(sensor_nh, private_nh, "pose", i);
      subscribe<geometry_msgs::TwistWithCovarianceStamped>(sensor_nh, private_nh, "twist", i);
    }
    publisher_ = nh.advertise<nav_msgs::Odometry>("odometry/filtered", 20);
  }

  void cycle(const ros::Time& now)
  {
    if (received_since_cycle_ == 0)
    {
      return;  // ekf_node does not repeat an unchanged state either
    }
    received_since_cycle_ = 0;
    nav_msgs::Odometry odometry;
    odometry.header.stamp = now;
    odometry.header.frame_id = "odom";
    odometry.child_frame_id = "base_link";
    publisher_.publish(odometry);
    if (broadcaster_)
    {
      geometry_msgs::TransformStamped transform;
      transform.header = odometry.header;
      transform.child_frame_id = odometry.child_frame_id;
      transform.transform.rotation.w = 1.0;
      transforms_.addOwn(transform);  // as ekf_node does
      broadcaster_->sendTransform(transform);
    }
  }

  // The conventional design's cycle source under simulated time.
  void onClock(const rosgraph_msgs::Clock::ConstPtr& tick)
  {
    if (next_cycle_.isZero() || tick->clock >= next_cycle_ || tick->clock < last_tick_)
    {
      cycle(tick->clock);
      next_cycle_ = tick->clock + period_;
    }
    last_tick_ = tick->clock;
  }

private:
  template <typename Message>
  void subscribe(ros::NodeHandle& nh, ros::NodeHandle& private_nh, const std::string& kind, int index)
  {
    std::string topic;
    if (private_nh.getParam(kind + std::to_string(index), topic))
    {
      subscribers_.push_back(
          nh.subscribe<Message>(topic, 10, [this](const typename Message::ConstPtr&) { ++received_since_cycle_; }));
    }
  }

  ros::Duration period_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> broadcaster_;
  wheelchair_localization::ros_interface::TransformLookup transforms_;
  std::vector<ros::Subscriber> subscribers_;
  ros::Publisher publisher_;
  long received_since_cycle_ = 0;
  ros::Time next_cycle_;
  ros::Time last_tick_;
};

}  // namespace

int main(int argc, char** argv)
{
  // ekf_node's loop comes with its start-up (network_thread_clock.h); the usual node with ros::init.
  if (std::find(argv, argv + argc, std::string("_design:=network_thread")) != argv + argc)
  {
    wheelchair_localization::ros_interface::initRosWithNetworkThreadClock(argc, argv, "roscpp_floor_node");
  }
  else
  {
    ros::init(argc, argv, "roscpp_floor_node");
  }
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  double frequency_hz = 30.0;
  private_nh.param("frequency", frequency_hz, frequency_hz);
  std::string design = "conventional";
  private_nh.param("design", design, design);
  std::string tf = "none";
  private_nh.param("tf", tf, tf);
  if (!(frequency_hz > 0.0) || (design != "conventional" && design != "network_thread") ||
      (tf != "none" && tf != "broadcast" && tf != "listen"))
  {
    ROS_FATAL(
        "roscpp_floor_node: frequency must be > 0, design one of conventional, network_thread, and tf one "
        "of none, broadcast, listen");
    return 2;
  }
  if (design == "network_thread")
  {
    std::unique_ptr<FloorNode> node;
    NetworkThreadCycles cycles(nh);
    cycles.add(frequency_hz, [&node](const ros::Time& now, const ros::Time&) { node->cycle(now); });
    node.reset(new FloorNode(nh, private_nh, &cycles.queue(), frequency_hz, tf));
    cycles.spin();
    return 0;
  }
  FloorNode node(nh, private_nh, nullptr, frequency_hz, tf);
  ros::Subscriber clock_subscriber;
  ros::Timer timer;
  if (ros::Time::isSimTime())
  {
    clock_subscriber = nh.subscribe("/clock", 1, &FloorNode::onClock, &node);
  }
  else
  {
    timer = nh.createTimer(ros::Duration(1.0 / frequency_hz),
                           [&node](const ros::TimerEvent& event) { node.cycle(event.current_real); });
  }
  ros::spin();
  return 0;
}
