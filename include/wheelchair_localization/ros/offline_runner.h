// ekf_node without a master: a bag's messages go, in the bag's order, through
// the node's own engine (EkfEngine) and cycle schedule, and each cycle's outputs
// are written to another bag. ROS time is the bag's: its /clock messages where
// it has them (each message then arrives at the last tick, as in a live node),
// otherwise ticks every 1/clock_hz and at each message's time, as rosbag play
// publishes them. For tuning on recordings and for running many simulated runs
// fast (replay_bag --offline, bench/accuracy).
#ifndef WHEELCHAIR_LOCALIZATION_ROS_OFFLINE_RUNNER_H
#define WHEELCHAIR_LOCALIZATION_ROS_OFFLINE_RUNNER_H

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <rosbag/bag.h>
#include <rosbag/message_instance.h>

#include "wheelchair_localization/ros/cycle_schedule.h"
#include "wheelchair_localization/ros/ekf_engine.h"

namespace wheelchair_localization
{
namespace ros_interface
{

struct OfflineOptions
{
  std::string node_namespace = "/";  // what relative topic names resolve against (the node's)
  double clock_hz = 100.0;           // rosbag play's default, for bags without /clock
};

struct OfflineSummary
{
  std::uint64_t messages_read = 0;
  std::uint64_t messages_to_sensors = 0;
  std::uint64_t messages_of_wrong_type = 0;  // on a sensor's topic, but not of its type
  std::uint64_t cycles = 0;
  std::uint64_t odometry_written = 0;
};

class OfflineRunner
{
public:
  OfflineRunner(const EkfNodeParameters& parameters, const OfflineOptions& options);

  // Reads `input_bag`, writes odometry/filtered (and accel/filtered, /tf) to `output_bag`. Throws
  // rosbag::BagException for a bag that cannot be read or written.
  OfflineSummary run(const std::string& input_bag, const std::string& output_bag);
  const EkfEngine& engine() const { return engine_; }

private:
  std::string resolve(const std::string& topic) const;
  void tick(const ros::Time& now, rosbag::Bag& output);
  void deliver(const rosbag::MessageInstance& message);

  OfflineOptions options_;
  EkfEngine engine_;
  CycleSchedule schedule_;
  CycleOutput output_;
  std::map<std::string, std::vector<SensorSubscriber*>> sensors_by_topic_;
  std::string odometry_topic_;
  std::string acceleration_topic_;
  std::string set_pose_topic_;
  OfflineSummary summary_;
};

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_OFFLINE_RUNNER_H
