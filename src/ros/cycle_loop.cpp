#include "wheelchair_localization/ros/cycle_loop.h"

#include "wheelchair_localization/ros/network_thread_cycles.h"
#include "wheelchair_localization/ros/parameter_reading.h"
#include "wheelchair_localization/ros/roscpp_timer_cycles.h"

namespace wheelchair_localization
{
namespace ros_interface
{

const char* eventLoopName(EventLoop loop)
{
  return loop == EventLoop::kRoscpp ? "roscpp" : "network_thread";
}

EventLoop readEventLoop(const ParameterSource& source, const std::string& name, EventLoop default_value)
{
  const std::string value = readString(source, name, eventLoopName(default_value));
  for (const EventLoop loop : { EventLoop::kNetworkThread, EventLoop::kRoscpp })
  {
    if (value == eventLoopName(loop))
    {
      return loop;
    }
  }
  throw ParameterError(name, "is '" + value + "', must be 'network_thread' or 'roscpp'");
}

std::unique_ptr<CycleLoop> makeCycleLoop(EventLoop loop, const ros::NodeHandle& nh)
{
  if (loop == EventLoop::kRoscpp)
  {
    return std::unique_ptr<CycleLoop>(new RoscppTimerCycles(nh));
  }
  return std::unique_ptr<CycleLoop>(new NetworkThreadCycles(nh));
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
