// Runs a node's periodic work ("cycles", every 1/frequency seconds of ROS time)
// in roscpp's network thread instead of a spinner and a timer thread
// (event_loop: network_thread, the default; see cycle_loop.h).
//
// That thread reads every socket; between two reads it calls us. We take the
// node's callbacks (sensors, /clock, services: everything the node registers
// on queue()) from their own queue, run a cycle when one is due, and then sleep
// until the next one (CycleSleepPolicy; under simulated time, until just after
// the /clock tick that makes it due is expected), so that the messages of one
// period are read in one wake-up. The usual design (a spinner thread woken
// per message, a timer thread, the network thread woken again by every publish)
// spends most of a message's CPU on those hand-offs, and ros::Timer polls at
// 1 kHz under simulated time. Under simulated time the node should be started
// with initRosWithNetworkThreadClock() (network_thread_clock.h), so that roscpp's
// own thread is not woken by every tick as well.
//
// Since everything runs in one thread, the node needs no locks; in exchange a
// cycle must not block (tf lookups here never wait), and the node's other
// traffic waits at most one sleep (0.05 s).
//
// Several nodes may share the loop (filter_host: the filters and navsat in one
// process), each with its own cycles: one wake-up serves every node whose cycle
// is due, so nodes started together at the same frequency (or at divisors of
// it) cycle in the same wake-ups. Each node's cycle runs on its own schedule;
// under simulated time the sleep follows the fastest node (the first added of
// those), and a slower one runs at the first wake-up at or after its time.
#ifndef WHEELCHAIR_LOCALIZATION_ROS_NETWORK_THREAD_CYCLES_H
#define WHEELCHAIR_LOCALIZATION_ROS_NETWORK_THREAD_CYCLES_H

#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include "wheelchair_localization/loop/cycle_sleep_policy.h"
#include "wheelchair_localization/ros/cycle_loop.h"
#include "wheelchair_localization/ros/cycle_schedule.h"
#include "wheelchair_localization/ros/network_thread_clock.h"

namespace wheelchair_localization
{
namespace ros_interface
{

class NetworkThreadCycles : public CycleLoop
{
public:
  explicit NetworkThreadCycles(const ros::NodeHandle& nh);
  EventLoop kind() const override { return EventLoop::kNetworkThread; }
  void add(double frequency_hz, Cycle cycle) override;
  // Called after the cycles that ran in one wake-up, before their publications are sent.
  void setAfterCycles(std::function<void()> after_cycles) override { after_cycles_ = std::move(after_cycles); }
  ros::CallbackQueue& queue() override { return queue_; }
  // The calling thread only serves the global queue, on which a well-behaved node has nothing.
  void spin() override;

private:
  void runBetweenReads();

  struct NodeCycles
  {
    CycleSchedule schedule;
    Cycle cycle;
  };

  ros::CallbackQueue queue_;
  std::vector<NodeCycles> nodes_;
  std::size_t lead_ = 0;  // the node with the shortest period: the sleep under simulated time follows it
  std::unique_ptr<loop::CycleSleepPolicy> sleep_policy_;  // for the lead's period
  std::function<void()> after_cycles_;
  std::unique_ptr<NetworkThreadClock> clock_;                 // under simulated time only
  ros::WallTime sleep_until_;                                 // under simulated time: the sleep after a cycle
  loop::TickSeen tick_seen_ = loop::TickSeen::kWithoutSleep;  // how the next due tick is being looked for
};

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_NETWORK_THREAD_CYCLES_H
