// Simulated time read in roscpp's network thread instead of roscpp's own.
//
// Under /use_sim_time roscpp subscribes /clock itself, on its internal callback
// queue: every tick then wakes roscpp's internal thread, which moves ros::Time
// while holding a lock the network thread also takes. At the 100-200 ticks per
// second of a bag replay that hand-off costs about 5% of ekf_node's CPU,
// and NetworkThreadCycles reads every tick in the network thread anyway.
//
// initRosWithNetworkThreadClock() is ros::init(argc, argv, name) plus one
// remapping that points roscpp's own /clock subscription at a topic nobody
// publishes (kUnreadClockTopic); NetworkThreadClock then subscribes /clock
// itself, on the node's queue, and sets ros::Time from each tick. A user's own
// remapping of /clock wins: the node then leaves the clock to roscpp.
#ifndef WHEELCHAIR_LOCALIZATION_ROS_NETWORK_THREAD_CLOCK_H
#define WHEELCHAIR_LOCALIZATION_ROS_NETWORK_THREAD_CLOCK_H

#include <string>

#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <ros/subscription_callback_helper.h>
#include <rosgraph_msgs/Clock.h>

namespace wheelchair_localization
{
namespace ros_interface
{

extern const char* const kUnreadClockTopic;

void initRosWithNetworkThreadClock(int& argc, char** argv, const std::string& node_name);

// Its two steps. The `from:=to` arguments, taken out of argv as ros::init does.
ros::M_string takeRemappingArguments(int& argc, char** argv);
// Adds /clock -> kUnreadClockTopic unless the user remaps the clock; true if added.
bool addNetworkThreadClockRemapping(ros::M_string& remappings);

// Under simulated time: subscribes /clock on `queue`; each tick becomes
// latest() and, where roscpp does not read the clock, ros::Time.
class NetworkThreadClock
{
public:
  NetworkThreadClock(const ros::NodeHandle& nh, ros::CallbackQueue* queue);
  ~NetworkThreadClock();
  NetworkThreadClock(const NetworkThreadClock&) = delete;
  NetworkThreadClock& operator=(const NetworkThreadClock&) = delete;

  // The newest tick read (roscpp's own clock may not have moved to it yet).
  const ros::Time& latest() const { return latest_; }
  // False where roscpp reads /clock itself (plain ros::init, or /clock remapped by the user).
  bool setsRosTime() const { return own_subscription_ != nullptr; }

private:
  void onTick(const rosgraph_msgs::Clock::ConstPtr& tick);

  ros::Time latest_;
  ros::Subscriber subscriber_;                           // where roscpp also reads the clock
  ros::SubscriptionCallbackHelperPtr own_subscription_;  // where we read /clock for roscpp
};

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_NETWORK_THREAD_CLOCK_H
