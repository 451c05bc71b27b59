// The usual roscpp node's loop (event_loop: roscpp; see cycle_loop.h): each
// node's cycles on a ros::Timer, its callbacks and the timers' events on one
// queue served by a ros::SingleThreadedSpinner in the thread that calls spin().
// roscpp's timer thread decides when a cycle is due; a cycle runs at
// ros::Time::now() when its event is taken from the queue, as
// robot_localization's periodic update does.
//
// Under simulated time roscpp's own thread moves ros::Time from /clock, as in
// any roscpp node. The nodes are started with initRosWithNetworkThreadClock()
// (the parameter that chooses the loop can only be read after ros::init), which
// takes roscpp's own subscription off /clock: this loop subscribes it again, on a
// queue of its own served by a thread of its own, as roscpp's internal one would
// be (roscpp's internal queue is not public API).
#ifndef WHEELCHAIR_LOCALIZATION_ROS_ROSCPP_TIMER_CYCLES_H
#define WHEELCHAIR_LOCALIZATION_ROS_ROSCPP_TIMER_CYCLES_H

#include <deque>
#include <functional>
#include <memory>

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include "wheelchair_localization/ros/cycle_loop.h"
#include "wheelchair_localization/ros/network_thread_clock.h"

namespace wheelchair_localization
{
namespace ros_interface
{

class RoscppTimerCycles : public CycleLoop
{
public:
  explicit RoscppTimerCycles(const ros::NodeHandle& nh);
  EventLoop kind() const override { return EventLoop::kRoscpp; }
  void add(double frequency_hz, Cycle cycle) override;
  void setAfterCycles(std::function<void()> after_cycles) override { after_cycles_ = std::move(after_cycles); }
  ros::CallbackQueue& queue() override { return queue_; }
  void spin() override;

private:
  struct NodeCycles
  {
    ros::Duration period;
    Cycle cycle;
    ros::Time last_cycle;
    ros::Timer timer;
  };
  void onTimer(NodeCycles& node);

  ros::NodeHandle nh_;
  ros::CallbackQueue queue_;
  std::deque<NodeCycles> nodes_;  // a deque: the timers' callbacks keep references to its elements
  std::function<void()> after_cycles_;
  // roscpp's /clock subscription and thread, where initRosWithNetworkThreadClock took them off.
  ros::CallbackQueue clock_queue_;
  std::unique_ptr<NetworkThreadClock> clock_;
  std::unique_ptr<ros::AsyncSpinner> clock_thread_;
};

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_ROSCPP_TIMER_CYCLES_H
