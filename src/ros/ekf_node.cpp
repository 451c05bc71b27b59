#include "wheelchair_localization/ros/ekf_node.h"

#include <stdexcept>
#include <string>

#include "wheelchair_localization/ros/network_thread_clock.h"
#include "wheelchair_localization/ros/parameter_reading.h"

namespace wheelchair_localization
{
namespace ros_interface
{

namespace
{
ros::ServiceServer checked(ros::ServiceServer server, const ros::NodeHandle& nh, const std::string& name)
{
  if (!server)
  {
    // roscpp refuses a second server of one name in a process (it has logged why).
    throw std::runtime_error("service " + nh.resolveName(name) +
                             " is already served in this process: remap it for one of the nodes");
  }
  return server;
}
}  // namespace

EkfNode::EkfNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh, const EkfNodeParameters& parameters,
                 CycleLoop& cycles, const SharedByProcess& shared)
  : engine_(parameters, shared.transforms)
  , transform_batch_(shared.transform_batch)
{
  if (transform_batch_ == nullptr)
  {
    tf_broadcaster_.reset(new tf2_ros::TransformBroadcaster());
  }
  engine_.setEnabled(!parameters.disabled_at_startup);
  cycles.add(parameters.frequency_hz,
             [this](const ros::Time& now, const ros::Time& previous_cycle) { cycle(now, previous_cycle); });
  // Every callback of ours runs in the loop's one thread, with the cycles: no locks (cycle_loop.h).
  ros::NodeHandle node_nh(nh);
  node_nh.setCallbackQueue(&cycles.queue());
  for (auto& sensor : engine_.sensors())
  {
    sensor_subscribers_.push_back(sensor->subscribe(node_nh));
    ROS_INFO_STREAM("ekf_node: " << sensor->parameters().name << " <- " << nh.resolveName(sensor->parameters().topic));
  }
  if (parameters.print_diagnostics)
  {
    diagnostics_.reset(new EkfDiagnostics(engine_.scheduler(), engine_.sensors(), engine_.transforms(),
                                          parameters.sensor_timeout_s, engine_.chairModel(), private_nh,
                                          eventLoopName(cycles.kind())));
  }
  odometry_publisher_ = nh.advertise<nav_msgs::Odometry>("odometry/filtered", 20);
  if (parameters.publish_acceleration)
  {
    acceleration_publisher_ = nh.advertise<geometry_msgs::AccelWithCovarianceStamped>("accel/filtered", 20);
  }
  set_pose_subscriber_ = node_nh.subscribe("set_pose", 1, &EkfNode::onSetPoseTopic, this);
  if (!parameters.chair_magnetic_field_topic.empty())
  {
    magnetic_field_subscriber_ =
        node_nh.subscribe(parameters.chair_magnetic_field_topic, 50, &EkfNode::onMagneticField, this);
    ROS_INFO_STREAM("ekf_node: magnetic field <- " << nh.resolveName(parameters.chair_magnetic_field_topic));
  }
  set_pose_service_ = checked(node_nh.advertiseService("set_pose", &EkfNode::onSetPose, this), nh, "set_pose");
  toggle_service_ = checked(node_nh.advertiseService("toggle", &EkfNode::onToggle, this), nh, "toggle");
  enable_service_ = checked(node_nh.advertiseService("enable", &EkfNode::onEnable, this), nh, "enable");
  // From the start, as robot_localization's listener: a transform published once and not latched
  // (a bag's /tf_static) would be missed by a listener made at the first lookup.
  engine_.transforms().listen(&cycles.queue());
}

void EkfNode::cycle(const ros::Time& now, const ros::Time& previous_cycle)
{
  engine_.cycle(now, previous_cycle, output_);
  if (output_.has_odometry)
  {
    odometry_publisher_.publish(output_.odometry);
  }
  if (output_.has_acceleration)
  {
    acceleration_publisher_.publish(output_.acceleration);
  }
  if (output_.has_transform)
  {
    if (transform_batch_ != nullptr)
    {
      transform_batch_->add(output_.transform);
    }
    else
    {
      tf_broadcaster_->sendTransform(output_.transform);
    }
  }
  if (diagnostics_)
  {
    if (!previous_cycle.isZero() && now < previous_cycle)
    {
      diagnostics_->clockJumpedBack((previous_cycle - now).toSec());
    }
    diagnostics_->update();
  }
}

void EkfNode::onSetPoseTopic(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& pose)
{
  engine_.applyPose(*pose);
}

bool EkfNode::onSetPose(SetPose::Request& request, SetPose::Response&)
{
  engine_.applyPose(request.pose);
  return true;
}

bool EkfNode::onToggle(ToggleFilterProcessing::Request& request, ToggleFilterProcessing::Response& response)
{
  if (request.on != engine_.enabled())
  {
    ROS_INFO_STREAM("ekf_node: filter processing " << (request.on ? "resumed" : "paused"));
  }
  engine_.setEnabled(request.on);
  response.status = true;
  return true;
}

bool EkfNode::onEnable(std_srvs::Empty::Request&, std_srvs::Empty::Response&)
{
  engine_.setEnabled(true);
  return true;
}

EkfNodeParameters loadEkfNodeParametersReporting(const ros::NodeHandle& private_nh)
{
  std::vector<std::string> ignored;
  EkfNodeParameters parameters = loadEkfNodeParameters(RosParameterSource(private_nh), ignored);
  for (const std::string& message : ignored)
  {
    ROS_WARN_STREAM("ekf_node " << private_nh.getNamespace() << ": " << message);
  }
  if (parameters.sensors.empty())
  {
    ROS_WARN_STREAM("ekf_node " << private_nh.getNamespace()
                                << ": no sensors configured (odom0, imu0, pose0, twist0, ...): nothing to fuse");
  }
  return parameters;
}

int runEkfNode(int argc, char** argv)
{
  initRosWithNetworkThreadClock(argc, argv, "ekf_node");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  EkfNodeParameters parameters;
  try
  {
    parameters = loadEkfNodeParametersReporting(private_nh);
  }
  catch (const ParameterError& error)
  {
    ROS_FATAL_STREAM("ekf_node: " << error.what());
    return 2;
  }
  const std::unique_ptr<CycleLoop> cycles = makeCycleLoop(parameters.event_loop, nh);  // outlives the node
  EkfNode node(nh, private_nh, parameters, *cycles);
  ROS_INFO_STREAM("ekf_node: event_loop " << eventLoopName(parameters.event_loop));
  cycles->spin();
  return 0;
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
