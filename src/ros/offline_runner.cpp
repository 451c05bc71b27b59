#include "wheelchair_localization/ros/offline_runner.h"

#include <boost/make_shared.hpp>
#include <rosbag/view.h>
#include <rosgraph_msgs/Clock.h>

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

struct OfflineRunner::Node
{
  Node(const OfflineNodeSetup& node_setup, double frequency_hz)
    : setup(node_setup)
    , schedule(ros::Duration(1.0 / frequency_hz))
  {}
  OfflineNodeSetup setup;
  CycleSchedule schedule;
  std::unique_ptr<EkfEngine> ekf;
  CycleOutput ekf_output;
  std::string odometry_topic;
  std::string acceleration_topic;
  std::unique_ptr<NavSatEngine> navsat;
  NavSatOutput navsat_output;
  std::string gps_odometry_topic;
  std::string filtered_gps_topic;

  TransformLookup& transforms() { return ekf ? ekf->transforms() : navsat->transforms(); }
};

OfflineRunner::OfflineRunner(const OfflineOptions& options) : options_(options)
{
  ros::Time::setNow(ros::Time());  // simulated time, not started until the first tick
}

OfflineRunner::~OfflineRunner() = default;

std::string OfflineRunner::resolve(const OfflineNodeSetup& setup, const std::string& name)
{
  const auto remapped = setup.remappings.find(name);
  const std::string& topic = remapped == setup.remappings.end() ? name : remapped->second;
  if (!topic.empty() && topic[0] == '/')
  {
    return topic;
  }
  const std::string& ns = setup.node_namespace;
  return ns.empty() || ns == "/" ? "/" + topic : (ns.back() == '/' ? ns + topic : ns + "/" + topic);
}

EkfEngine& OfflineRunner::addFilter(const OfflineNodeSetup& setup, const EkfNodeParameters& parameters)
{
  nodes_.emplace_back(new Node(setup, parameters.frequency_hz));
  Node& node = *nodes_.back();
  node.ekf.reset(new EkfEngine(parameters));
  EkfEngine& engine = *node.ekf;
  engine.setEnabled(!parameters.disabled_at_startup);
  for (auto& owned : engine.sensors())
  {
    SensorSubscriber* sensor = owned.get();
    const std::string topic = resolve(setup, sensor->parameters().topic);
    switch (sensor->parameters().type)
    {
      case SensorType::kOdometry:
        odometry_handlers_[topic].push_back([sensor](const nav_msgs::Odometry::ConstPtr& m) { sensor->onOdometry(m); });
        topic_types_[topic] = "nav_msgs/Odometry";
        break;
      case SensorType::kImu:
        imu_handlers_[topic].push_back([sensor](const sensor_msgs::Imu::ConstPtr& m) { sensor->onImu(m); });
        topic_types_[topic] = "sensor_msgs/Imu";
        break;
      case SensorType::kPose:
        pose_handlers_[topic].push_back(
            [sensor](const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& m) { sensor->onPose(m); });
        topic_types_[topic] = "geometry_msgs/PoseWithCovarianceStamped";
        break;
      case SensorType::kTwist:
        twist_handlers_[topic].push_back(
            [sensor](const geometry_msgs::TwistWithCovarianceStamped::ConstPtr& m) { sensor->onTwist(m); });
        topic_types_[topic] = "geometry_msgs/TwistWithCovarianceStamped";
        break;
    }
  }
  if (!parameters.chair_magnetic_field_topic.empty())
  {
    const std::string topic = resolve(setup, parameters.chair_magnetic_field_topic);
    magnetic_field_handlers_[topic].push_back(
        [&engine](const sensor_msgs::MagneticField::ConstPtr& m) { engine.onMagneticField(*m); });
    topic_types_[topic] = "sensor_msgs/MagneticField";
  }
  pose_handlers_[resolve(setup, "set_pose")].push_back(
      [&engine](const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& m) { engine.applyPose(*m); });
  node.odometry_topic = resolve(setup, "odometry/filtered");
  node.acceleration_topic = resolve(setup, "accel/filtered");
  filter_list_.emplace_back(setup, &engine);
  return engine;
}

NavSatEngine& OfflineRunner::addNavSat(const OfflineNodeSetup& setup, const NavSatParameters& parameters)
{
  nodes_.emplace_back(new Node(setup, parameters.frequency_hz));
  Node& node = *nodes_.back();
  node.navsat.reset(new NavSatEngine(parameters));
  NavSatEngine& engine = *node.navsat;
  imu_handlers_[resolve(setup, "imu/data")].push_back(
      [&engine](const sensor_msgs::Imu::ConstPtr& m) { engine.onImu(*m); });
  fix_handlers_[resolve(setup, "gps/fix")].push_back(
      [&engine](const sensor_msgs::NavSatFix::ConstPtr& m) { engine.onFix(*m); });
  odometry_handlers_[resolve(setup, "odometry/filtered")].push_back(
      [&engine](const nav_msgs::Odometry::ConstPtr& m) { engine.onOdometry(*m); });
  node.gps_odometry_topic = resolve(setup, "odometry/gps");
  node.filtered_gps_topic = resolve(setup, "gps/filtered");
  return engine;
}

template <typename Message>
void OfflineRunner::publish(const std::string& topic, const Message& message, const ros::Time& now,
                            const Handlers<Message>& handlers)
{
  output_->write(topic, now, message);
  ++summary_.outputs_written;
  const auto found = handlers.find(topic);
  if (found == handlers.end())
  {
    return;
  }
  const typename Message::ConstPtr shared = boost::make_shared<const Message>(message);
  for (const auto& handler : found->second)
  {
    handler(shared);
    ++summary_.messages_delivered;
  }
}

void OfflineRunner::publishTransform(const geometry_msgs::TransformStamped& transform, bool is_static, const Node* from,
                                     const ros::Time& now)
{
  tf2_msgs::TFMessage message;
  message.transforms.push_back(transform);
  output_->write(is_static ? "/tf_static" : "/tf", now, message);
  ++summary_.outputs_written;
  for (auto& node : nodes_)
  {
    if (node.get() != from)  // a node keeps its own transforms already (TransformLookup::addOwn)
    {
      node->transforms().insert(message, is_static, "/" + from->setup.name);
    }
  }
}

void OfflineRunner::tick(const ros::Time& now)
{
  ros::Time::setNow(now);
  for (auto& owned : nodes_)
  {
    Node& node = *owned;
    if (!node.schedule.due(now))
    {
      continue;
    }
    const ros::Time previous = node.schedule.lastCycle();
    node.schedule.ran(now);
    ++summary_.cycles;
    if (node.ekf)
    {
      node.ekf->cycle(now, previous, node.ekf_output);
      if (node.ekf_output.has_odometry)
      {
        publish(node.odometry_topic, node.ekf_output.odometry, now, odometry_handlers_);
      }
      if (node.ekf_output.has_acceleration)
      {
        output_->write(node.acceleration_topic, now, node.ekf_output.acceleration);
        ++summary_.outputs_written;
      }
      if (node.ekf_output.has_transform)
      {
        publishTransform(node.ekf_output.transform, false, &node, now);
      }
      continue;
    }
    node.navsat->cycle(node.navsat_output);
    geometry_msgs::TransformStamped utm;
    if (node.navsat->takeUtmTransform(utm))
    {
      publishTransform(utm, true, &node, now);
    }
    if (node.navsat_output.has_gps_odometry)
    {
      publish(node.gps_odometry_topic, node.navsat_output.gps_odometry, now, odometry_handlers_);
    }
    if (node.navsat_output.has_filtered_gps)
    {
      publish(node.filtered_gps_topic, node.navsat_output.filtered_gps, now, fix_handlers_);
    }
  }
}

void OfflineRunner::deliverFromBag(const rosbag::MessageInstance& message)
{
  const std::string& topic = message.getTopic();
  if (topic == "/tf" || topic == "/tf_static")
  {
    if (const auto tf = message.instantiate<tf2_msgs::TFMessage>())
    {
      for (auto& node : nodes_)
      {
        node->transforms().insert(*tf, topic == "/tf_static", message.getCallerId());
      }
    }
    return;
  }
  const auto type = topic_types_.find(topic);
  bool delivered = false;
  const auto deliver = [&](const auto& handlers, const auto& typed) {
    const auto found = handlers.find(topic);
    if (typed && found != handlers.end())
    {
      for (const auto& handler : found->second)
      {
        handler(typed);
        ++summary_.messages_delivered;
      }
      delivered = true;
    }
  };
  const std::string& datatype = message.getDataType();
  if (datatype == "nav_msgs/Odometry")
  {
    deliver(odometry_handlers_, message.instantiate<nav_msgs::Odometry>());
  }
  else if (datatype == "sensor_msgs/Imu")
  {
    deliver(imu_handlers_, message.instantiate<sensor_msgs::Imu>());
  }
  else if (datatype == "geometry_msgs/PoseWithCovarianceStamped")
  {
    deliver(pose_handlers_, message.instantiate<geometry_msgs::PoseWithCovarianceStamped>());
  }
  else if (datatype == "geometry_msgs/TwistWithCovarianceStamped")
  {
    deliver(twist_handlers_, message.instantiate<geometry_msgs::TwistWithCovarianceStamped>());
  }
  else if (datatype == "sensor_msgs/NavSatFix")
  {
    deliver(fix_handlers_, message.instantiate<sensor_msgs::NavSatFix>());
  }
  else if (datatype == "sensor_msgs/MagneticField")
  {
    deliver(magnetic_field_handlers_, message.instantiate<sensor_msgs::MagneticField>());
  }
  if (!delivered && type != topic_types_.end())
  {
    ++summary_.messages_of_wrong_type;
    ROS_WARN_STREAM_ONCE("ekf_offline: " << topic << " carries " << datatype << ", not the " << type->second
                                         << " a node reads there: not fused");
  }
}

OfflineSummary OfflineRunner::run(const std::string& input_bag, const std::string& output_bag)
{
  rosbag::Bag input(input_bag, rosbag::bagmode::Read);
  BagWriter output(output_bag);
  output_ = &output;
  rosbag::View view(input);
  bool has_clock = false;
  for (const rosbag::ConnectionInfo* connection : view.getConnections())
  {
    has_clock = has_clock || connection->topic == "/clock";
  }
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
          tick(clock->clock);
        }
        continue;
      }
    }
    else
    {
      bag_clock.advanceTo(message.getTime(), [this](const ros::Time& now) { tick(now); });
    }
    deliverFromBag(message);
  }
  output.close();
  output_ = nullptr;
  return summary_;
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
