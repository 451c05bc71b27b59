#include "wheelchair_localization/ros/roscpp_timer_cycles.h"

#include <stdexcept>
#include <utility>

#include <ros/names.h>

namespace wheelchair_localization
{
namespace ros_interface
{

RoscppTimerCycles::RoscppTimerCycles(const ros::NodeHandle& nh) : nh_(nh)
{
  if (ros::Time::isSimTime() && ros::names::remap("/clock") == kUnreadClockTopic)
  {
    clock_.reset(new NetworkThreadClock(nh, &clock_queue_));
    clock_thread_.reset(new ros::AsyncSpinner(1, &clock_queue_));
    clock_thread_->start();
  }
}

void RoscppTimerCycles::add(double frequency_hz, Cycle cycle)
{
  if (!(frequency_hz > 0.0))
  {
    throw std::invalid_argument("RoscppTimerCycles: frequency_hz must be > 0");
  }
  nodes_.push_back(NodeCycles{ ros::Duration(1.0 / frequency_hz), std::move(cycle), ros::Time(), ros::Timer() });
}

void RoscppTimerCycles::spin()
{
  if (nodes_.empty())
  {
    throw std::logic_error("RoscppTimerCycles::spin: no node's cycles added");
  }
  for (NodeCycles& node : nodes_)
  {
    NodeCycles* const cycles = &node;
    ros::TimerOptions options(
        node.period, [this, cycles](const ros::TimerEvent&) { onTimer(*cycles); }, &queue_);
    node.timer = nh_.createTimer(options);
  }
  ros::SingleThreadedSpinner spinner;
  spinner.spin(&queue_);
  for (NodeCycles& node : nodes_)
  {
    node.timer.stop();
  }
}

void RoscppTimerCycles::onTimer(NodeCycles& node)
{
  const ros::Time now = ros::Time::now();
  if (now.isZero())
  {
    return;  // simulated time before its first tick
  }
  node.cycle(now, node.last_cycle);
  node.last_cycle = now;
  if (after_cycles_)
  {
    after_cycles_();
  }
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
