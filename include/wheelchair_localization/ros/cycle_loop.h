// How a node's callbacks and its periodic work ("cycles", every 1/frequency
// seconds of ROS time) are run: the loop behind ekf_node, navsat_transform_node
// and filter_host, chosen by their `event_loop` parameter.
//
// - "network_thread" (NetworkThreadCycles, the default): everything in roscpp's
//   network thread, between its socket reads, one wake-up per period. Less than
//   half the CPU of the roscpp loop (bench/replay, docs/design/event_loop.md), at
//   the price of roscpp internals (the poll manager's listener) and callbacks
//   that must never block.
// - "roscpp" (RoscppTimerCycles): the usual roscpp node, a ros::Timer per node
//   and a single-threaded spinner on the node's queue, roscpp's own thread
//   moving the simulated clock; no roscpp internals. The fallback where the
//   network-thread loop misbehaves, and the reference it is measured against.
//
// Both run callbacks and cycles in one thread (so a node needs no locks) and hand
// a cycle the same arguments; transform_timeout works the same in both (a
// measurement waits for its transform across cycles, SensorSubscriber).
//
// Lifecycle: construct; add() each node's cycles and register its callbacks on
// queue() (the constructing thread); spin() until shutdown (the calling thread,
// which then serves nothing else). Cycles and callbacks run in the loop's thread.
#ifndef WHEELCHAIR_LOCALIZATION_ROS_CYCLE_LOOP_H
#define WHEELCHAIR_LOCALIZATION_ROS_CYCLE_LOOP_H

#include <functional>
#include <memory>
#include <string>

#include <ros/callback_queue.h>
#include <ros/node_handle.h>
#include <ros/time.h>

#include "wheelchair_localization/ros/parameter_source.h"

namespace wheelchair_localization
{
namespace ros_interface
{

enum class EventLoop
{
  kNetworkThread,
  kRoscpp,
};

// "network_thread", "roscpp".
const char* eventLoopName(EventLoop loop);
// The parameter `name` (absent: default_value); ParameterError naming the accepted values otherwise.
EventLoop readEventLoop(const ParameterSource& source, const std::string& name, EventLoop default_value);

class CycleLoop
{
public:
  // previous_cycle: the time of the cycle before (zero before the first); later
  // than `now` after the clock jumped back.
  using Cycle = std::function<void(const ros::Time& now, const ros::Time& previous_cycle)>;

  virtual ~CycleLoop() = default;
  virtual EventLoop kind() const = 0;
  // One node's cycles, every 1/frequency_hz (> 0) seconds of ROS time; before spin().
  virtual void add(double frequency_hz, Cycle cycle) = 0;
  // Called after the cycles of one wake-up (filter_host sends their transforms together).
  virtual void setAfterCycles(std::function<void()> after_cycles) = 0;
  // The queue the nodes' callbacks go on (ros::NodeHandle::setCallbackQueue).
  virtual ros::CallbackQueue& queue() = 0;
  // Until shutdown.
  virtual void spin() = 0;
};

// The loop `loop` names. Under simulated time it reads /clock through nh.
std::unique_ptr<CycleLoop> makeCycleLoop(EventLoop loop, const ros::NodeHandle& nh);

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_CYCLE_LOOP_H
