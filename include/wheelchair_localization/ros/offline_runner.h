// ekf_node (and navsat_transform_node) without a master: a bag's messages go,
// in the bag's order, through the nodes' own engines (EkfEngine, NavSatEngine)
// and cycle schedules, and every output is both handed to the other nodes that
// subscribe to it and written to another bag. ROS time is the bag's: its /clock
// messages where it has them (each message then arrives at the last tick, as in
// a live node), otherwise ticks every 1/clock_hz and at each message's time, as
// rosbag play publishes them. Several nodes make a pipeline as a launch file
// would (each with its namespace and remappings): an odom filter, navsat and a
// map filter of the outdoor chair run together. For tuning on recordings and
// for running many simulated runs fast (replay_bag --offline, the benchmarks).
#ifndef WHEELCHAIR_LOCALIZATION_ROS_OFFLINE_RUNNER_H
#define WHEELCHAIR_LOCALIZATION_ROS_OFFLINE_RUNNER_H

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <rosbag/bag.h>
#include <rosbag/message_instance.h>
#include <tf2_msgs/TFMessage.h>

#include "wheelchair_localization/ros/bag_writer.h"
#include "wheelchair_localization/ros/cycle_schedule.h"
#include "wheelchair_localization/ros/ekf_engine.h"
#include "wheelchair_localization/ros/navsat_engine.h"

namespace wheelchair_localization
{
namespace ros_interface
{

struct OfflineOptions
{
  double clock_hz = 100.0;  // rosbag play's default, for bags without /clock
};

// A node's name, namespace ("/" or "/chair") and remappings (as <remap from= to=>, unresolved names).
struct OfflineNodeSetup
{
  std::string name;
  std::string node_namespace = "/";
  std::map<std::string, std::string> remappings;
};

struct OfflineSummary
{
  std::uint64_t messages_read = 0;
  std::uint64_t messages_delivered = 0;      // to a node's subscription (bag and other nodes' outputs)
  std::uint64_t messages_of_wrong_type = 0;  // on a subscribed topic, but not of its type
  std::uint64_t cycles = 0;
  std::uint64_t outputs_written = 0;
};

class OfflineRunner
{
public:
  explicit OfflineRunner(const OfflineOptions& options = OfflineOptions());
  ~OfflineRunner();

  // Nodes run in the order they are added; each cycle's outputs reach the nodes after it at once.
  EkfEngine& addFilter(const OfflineNodeSetup& setup, const EkfNodeParameters& parameters);
  NavSatEngine& addNavSat(const OfflineNodeSetup& setup, const NavSatParameters& parameters);

  // Reads `input_bag`, writes every node's outputs to `output_bag`. Throws rosbag::BagException for a bag
  // that cannot be read, std::runtime_error for one that cannot be written.
  OfflineSummary run(const std::string& input_bag, const std::string& output_bag);
  // The filters added, with their setups, in order (for summaries).
  const std::vector<std::pair<OfflineNodeSetup, const EkfEngine*>>& filters() const { return filter_list_; }

  // A name resolved as a node with `setup` would resolve it.
  static std::string resolve(const OfflineNodeSetup& setup, const std::string& name);

private:
  struct Node;
  template <typename Message>
  using Handlers = std::map<std::string, std::vector<std::function<void(const boost::shared_ptr<const Message>&)>>>;

  void tick(const ros::Time& now);
  void deliverFromBag(const rosbag::MessageInstance& message);
  template <typename Message>
  void publish(const std::string& topic, const Message& message, const ros::Time& now,
               const Handlers<Message>& handlers);
  void publishTransform(const geometry_msgs::TransformStamped& transform, bool is_static, const Node* from,
                        const ros::Time& now);

  OfflineOptions options_;
  std::vector<std::unique_ptr<Node>> nodes_;
  std::vector<std::pair<OfflineNodeSetup, const EkfEngine*>> filter_list_;
  Handlers<nav_msgs::Odometry> odometry_handlers_;
  Handlers<sensor_msgs::Imu> imu_handlers_;
  Handlers<geometry_msgs::PoseWithCovarianceStamped> pose_handlers_;
  Handlers<geometry_msgs::TwistWithCovarianceStamped> twist_handlers_;
  Handlers<sensor_msgs::NavSatFix> fix_handlers_;
  Handlers<sensor_msgs::MagneticField> magnetic_field_handlers_;
  std::map<std::string, std::string> topic_types_;  // of what the nodes subscribe to, for the wrong-type count
  BagWriter* output_ = nullptr;
  OfflineSummary summary_;
};

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_OFFLINE_RUNNER_H
