#include "wheelchair_localization/ros/navsat_transform_node.h"

#include "wheelchair_localization/ros/network_thread_clock.h"
#include "wheelchair_localization/ros/parameter_reading.h"

namespace wheelchair_localization
{
namespace ros_interface
{

NavSatTransformNode::NavSatTransformNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh,
                                         const NavSatParameters& parameters, CycleLoop& cycles,
                                         const SharedByProcess& shared)
  : engine_(parameters, shared.transforms)
  , updater_(nh, private_nh, private_nh.getNamespace())
{
  cycles.add(parameters.frequency_hz, [this](const ros::Time&, const ros::Time&) { cycle(); });
  // Every callback of ours runs in the loop's one thread, with the cycles (cycle_loop.h).
  ros::NodeHandle node_nh(nh);
  node_nh.setCallbackQueue(&cycles.queue());
  ros::NodeHandle node_private_nh(private_nh);
  node_private_nh.setCallbackQueue(&cycles.queue());
  imu_subscriber_ = node_nh.subscribe("imu/data", 10, &NavSatTransformNode::onImu, this);
  fix_subscriber_ = node_nh.subscribe("gps/fix", 10, &NavSatTransformNode::onFix, this);
  odometry_subscriber_ = node_nh.subscribe("odometry/filtered", 10, &NavSatTransformNode::onOdometry, this);
  gps_odometry_publisher_ = nh.advertise<nav_msgs::Odometry>("odometry/gps", 10);
  if (parameters.publish_filtered_gps)
  {
    filtered_gps_publisher_ = nh.advertise<sensor_msgs::NavSatFix>("gps/filtered", 10);
  }
  datum_service_ = node_private_nh.advertiseService("datum", &NavSatTransformNode::onSetDatum, this);
  from_ll_service_ = node_private_nh.advertiseService("fromLL", &NavSatTransformNode::onFromLL, this);
  to_ll_service_ = node_private_nh.advertiseService("toLL", &NavSatTransformNode::onToLL, this);
  updater_.setHardwareID("navsat_transform");
  updater_.add("navsat_transform",
               [this](diagnostic_updater::DiagnosticStatusWrapper& status) { engine_.diagnose(status); });
  engine_.transforms().listen(&cycles.queue());
  broadcastUtmTransform();
}

void NavSatTransformNode::onImu(const sensor_msgs::Imu::ConstPtr& imu)
{
  engine_.onImu(*imu);
}

void NavSatTransformNode::onFix(const sensor_msgs::NavSatFix::ConstPtr& fix)
{
  engine_.onFix(*fix);
}

void NavSatTransformNode::onOdometry(const nav_msgs::Odometry::ConstPtr& odometry)
{
  engine_.onOdometry(*odometry);
}

void NavSatTransformNode::cycle()
{
  engine_.cycle(output_);
  if (!engine_.needsImu() && imu_subscriber_)
  {
    imu_subscriber_.shutdown();
    ROS_INFO("navsat_transform: datum set; imu/data no longer read (its heading sets the datum only)");
  }
  broadcastUtmTransform();
  if (output_.has_gps_odometry)
  {
    gps_odometry_publisher_.publish(output_.gps_odometry);
  }
  if (output_.has_filtered_gps)
  {
    filtered_gps_publisher_.publish(output_.filtered_gps);
  }
  updater_.update();
}

void NavSatTransformNode::broadcastUtmTransform()
{
  geometry_msgs::TransformStamped transform;
  if (engine_.takeUtmTransform(transform))
  {
    static_broadcaster_.sendTransform(transform);
  }
}

bool NavSatTransformNode::onSetDatum(SetDatum::Request& request, SetDatum::Response&)
{
  const bool set = engine_.setDatum(request.latitude, request.longitude, request.altitude, request.orientation);
  broadcastUtmTransform();
  return set;
}

bool NavSatTransformNode::onFromLL(FromLL::Request& request, FromLL::Response& response)
{
  navsat::GeoPoint point;
  point.latitude_deg = request.latitude;
  point.longitude_deg = request.longitude;
  point.altitude_m = request.altitude;
  if (!engine_.transform().hasDatum() || !navsat::isValid(point))
  {
    return false;
  }
  const Eigen::Vector3d world = engine_.transform().toWorld(point);
  response.map_point.x = world.x();
  response.map_point.y = world.y();
  response.map_point.z = engine_.parameters().zero_altitude ? 0.0 : world.z();
  return true;
}

bool NavSatTransformNode::onToLL(ToLL::Request& request, ToLL::Response& response)
{
  const Eigen::Vector3d world(request.map_point.x, request.map_point.y, request.map_point.z);
  if (!engine_.transform().hasDatum() || !world.allFinite())
  {
    return false;
  }
  const navsat::GeoPoint point = engine_.transform().toGeodetic(world);
  response.latitude = point.latitude_deg;
  response.longitude = point.longitude_deg;
  response.altitude = point.altitude_m;
  return true;
}

}  // namespace ros_interface
}  // namespace wheelchair_localization

namespace wheelchair_localization
{
namespace ros_interface
{

NavSatParameters loadNavSatParametersReporting(const ros::NodeHandle& private_nh)
{
  const NavSatParameters parameters = loadNavSatParameters(RosParameterSource(private_nh));
  if (parameters.transform_timeout_s > 0.0)
  {
    ROS_WARN_STREAM("navsat_transform_node " << private_nh.getNamespace() << ": " << kTransformTimeoutNotice);
  }
  return parameters;
}

int runNavSatTransformNode(int argc, char** argv)
{
  initRosWithNetworkThreadClock(argc, argv, "navsat_transform_node");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  NavSatParameters parameters;
  try
  {
    parameters = loadNavSatParametersReporting(private_nh);
  }
  catch (const ParameterError& error)
  {
    ROS_FATAL_STREAM("navsat_transform_node: " << error.what());
    return 2;
  }
  const std::unique_ptr<CycleLoop> cycles = makeCycleLoop(parameters.event_loop, nh);  // outlives the node
  NavSatTransformNode node(nh, private_nh, parameters, *cycles);
  cycles->spin();
  return 0;
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
