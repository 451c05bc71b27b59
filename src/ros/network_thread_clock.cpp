#include "wheelchair_localization/ros/network_thread_clock.h"

#include <ros/names.h>
#include <ros/subscribe_options.h>
#include <ros/topic_manager.h>

namespace wheelchair_localization
{
namespace ros_interface
{

const char* const kUnreadClockTopic = "/wheelchair_localization/clock_read_by_network_thread";

namespace
{
constexpr const char* kClockTopic = "/clock";

bool remapsClock(const std::string& from)
{
  // A relative "clock" is /clock only in the root namespace, but a user who remaps it
  // means the clock in any namespace: leave the clock to roscpp then.
  return from == kClockTopic || from == "clock";
}
}  // namespace

ros::M_string takeRemappingArguments(int& argc, char** argv)
{
  // As ros::init(argc, argv, ...) does: every `from:=to` after the program name leaves argv.
  ros::M_string remappings;
  int kept = 0;
  for (int i = 0; i < argc; ++i)
  {
    const std::string argument = argv[i];
    const std::size_t separator = argument.find(":=");
    if (i > 0 && separator != std::string::npos)
    {
      remappings[argument.substr(0, separator)] = argument.substr(separator + 2);
      continue;
    }
    argv[kept++] = argv[i];
  }
  argc = kept;
  return remappings;
}

bool addNetworkThreadClockRemapping(ros::M_string& remappings)
{
  for (const auto& remapping : remappings)
  {
    if (remapsClock(remapping.first))
    {
      return false;
    }
  }
  remappings[kClockTopic] = kUnreadClockTopic;
  return true;
}

void initRosWithNetworkThreadClock(int& argc, char** argv, const std::string& node_name)
{
  ros::M_string remappings = takeRemappingArguments(argc, argv);
  addNetworkThreadClockRemapping(remappings);
  ros::init(remappings, node_name);
}

NetworkThreadClock::NetworkThreadClock(const ros::NodeHandle& nh, ros::CallbackQueue* queue)
{
  if (ros::names::remap(kClockTopic) != kUnreadClockTopic)
  {
    ros::NodeHandle clock_nh(nh);
    clock_nh.setCallbackQueue(queue);
    subscriber_ = clock_nh.subscribe(kClockTopic, 1, &NetworkThreadClock::onTick, this);
    return;
  }
  // ros::NodeHandle would apply the remapping that keeps roscpp off /clock: subscribe
  // through roscpp's topic manager with the name as it is.
  ros::SubscribeOptions options;
  options.init<rosgraph_msgs::Clock>(kClockTopic, 1,
                                     [this](const rosgraph_msgs::Clock::ConstPtr& tick) { onTick(tick); });
  options.callback_queue = queue;
  if (!ros::TopicManager::instance()->subscribe(options))
  {
    throw ros::Exception(std::string("could not subscribe ") + kClockTopic);
  }
  own_subscription_ = options.helper;
}

NetworkThreadClock::~NetworkThreadClock()
{
  if (own_subscription_ && ros::TopicManager::instance())
  {
    ros::TopicManager::instance()->unsubscribe(kClockTopic, own_subscription_);
  }
}

void NetworkThreadClock::onTick(const rosgraph_msgs::Clock::ConstPtr& tick)
{
  latest_ = tick->clock;
  if (setsRosTime())
  {
    ros::Time::setNow(tick->clock);
  }
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
