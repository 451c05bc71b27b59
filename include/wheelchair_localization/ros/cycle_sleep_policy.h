// How long ekf_node's network thread sleeps after a filter cycle. The filter
// fuses only at cycle times, so a message that arrives between cycles gains
// nothing by being read at once; while the thread sleeps, arrivals wait in the
// socket buffers and the next wake-up reads them all in one batch. A wake-up is
// most of what a message costs, so this is most of the node's CPU budget.
// ROS-free: times are plain seconds, so the policy is unit-tested on its own.
#ifndef WHEELCHAIR_LOCALIZATION_ROS_CYCLE_SLEEP_POLICY_H
#define WHEELCHAIR_LOCALIZATION_ROS_CYCLE_SLEEP_POLICY_H

#include <cstddef>
#include <deque>

namespace wheelchair_localization
{
namespace ros_interface
{

class CycleSleepPolicy
{
public:
  // period_s: the filter's cycle period in ROS time. maximum_sleep_s bounds how
  // long the node's other traffic (services, tf, new connections) may wait.
  CycleSleepPolicy(double period_s, double maximum_sleep_s);

  // Wall-clock ROS time: the next cycle's time is known, so sleep until it.
  double sleepUntilCycle(double now_s, double next_cycle_s) const;

  // Simulated time: the tick that makes the next cycle due arrives on a socket
  // and has to be waited for there. Sleep a safe fraction of the wall time the
  // clock takes to advance one period, learnt from the cycles recorded here;
  // zero while there is no estimate (start, or just after a pause or a jump).
  void recordSimulatedCycle(double ros_time_s, double wall_time_s);
  double sleepBeforeTick() const;

  // Wall seconds per simulated second over the recent cycles; 0 while unknown.
  double wallPerRosSecond() const;

private:
  struct Cycle
  {
    double ros_time_s;
    double wall_time_s;
  };

  double period_s_;
  double maximum_sleep_s_;
  std::deque<Cycle> recent_;
};

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_CYCLE_SLEEP_POLICY_H
