// How long ekf_node's network thread sleeps after a filter cycle. The filter
// fuses only at cycle times, so a message that arrives between cycles gains
// nothing by being read at once; while the thread sleeps, arrivals wait in the
// socket buffers and the next wake-up reads them all in one batch. A wake-up is
// most of what a message costs, so this is most of the node's CPU budget.
// ROS-free: times are plain seconds, so the policy is unit-tested on its own.
#ifndef WHEELCHAIR_LOCALIZATION_LOOP_CYCLE_SLEEP_POLICY_H
#define WHEELCHAIR_LOCALIZATION_LOOP_CYCLE_SLEEP_POLICY_H

#include <cstddef>
#include <deque>

namespace wheelchair_localization
{
namespace loop
{

// Under simulated time, how the tick that made a cycle due was found.
enum class TickSeen
{
  kAfterWaiting,  // the thread woke, found no tick, and waited on the socket: read as it arrived
  kOnWaking,      // already in the socket when the thread woke: it arrived during the sleep
  kWithoutSleep,  // no sleep since the cycle before (start-up, or catching up a late cycle)
};

class CycleSleepPolicy
{
public:
  // period_s: the filter's cycle period in ROS time. maximum_sleep_s bounds how
  // long the node's other traffic (services, tf, new connections) may wait.
  CycleSleepPolicy(double period_s, double maximum_sleep_s);

  // Wall-clock ROS time: the next cycle's time is known, so sleep until it.
  double sleepUntilCycle(double now_s, double next_cycle_s) const;

  // Simulated time: the tick that makes the next cycle due arrives on a socket.
  // Waking before it and waiting on the socket costs a second wake-up per
  // cycle, so the thread sleeps until just after the tick is expected: its
  // arrival is predicted from the last tick that was waited for (an arrival time
  // seen as it happened) and the playback rate, learnt from such arrivals.
  // Every few cycles the thread wakes early on purpose to see a tick arrive
  // again, so the prediction follows the clock without relying on late
  // wake-ups, whose times say only that the tick had come before.
  //
  // A cycle ran at wall_time_s on a tick stamped ros_time_s; it was due at
  // due_s (the cycle grid's time, or the tick's when the grid restarted).
  void recordSimulatedCycle(double due_s, double ros_time_s, double wall_time_s, TickSeen seen);
  // The wall time to sleep until before the cycle due at next_due_s: at least
  // wall_now_s, at most maximum_sleep_s later; wall_now_s while the rate is
  // unknown (start, or just after a pause or a jump).
  double wakeBeforeTick(double next_due_s, double wall_now_s);

  double periodS() const { return period_s_; }

  // Wall seconds per simulated second over the recent arrivals; 0 while unknown.
  double wallPerRosSecond() const;

private:
  struct SeenTick  // a tick seen arriving
  {
    double ros_time_s;
    double wall_time_s;
  };
  struct Arrival
  {
    double due_s;
    double wall_time_s;
  };

  void learnRate(double ros_time_s, double wall_time_s);

  double period_s_;
  double maximum_sleep_s_;
  std::deque<SeenTick> recent_;
  bool has_arrival_ = false;
  Arrival arrival_{ 0.0, 0.0 };  // the last tick seen arriving, or a correction of it
  int wakes_since_probe_ = 0;
  bool probing_ = false;  // the current sleep ends early to see the tick arrive
  bool probe_again_ = false;
};

}  // namespace loop
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_LOOP_CYCLE_SLEEP_POLICY_H
