// When ekf_node's cycles fall due in ROS time: every period, keeping the phase
// of the first, never catching up on missed cycles (one late cycle, then the
// next period from it), and at once after the clock jumped back. Shared by the
// node (NetworkThreadCycles) and the offline runner, so both cycle at the same
// times for the same clock.
#ifndef WHEELCHAIR_LOCALIZATION_ROS_CYCLE_SCHEDULE_H
#define WHEELCHAIR_LOCALIZATION_ROS_CYCLE_SCHEDULE_H

#include <ros/time.h>

namespace wheelchair_localization
{
namespace ros_interface
{

class CycleSchedule
{
public:
  explicit CycleSchedule(const ros::Duration& period) : period_(period) {}

  bool due(const ros::Time& now) const
  {
    return !now.isZero() && (next_cycle_.isZero() || now >= next_cycle_ || jumpedBack(now));
  }
  // Records a cycle run at `now`; returns the time it was due at.
  ros::Time ran(const ros::Time& now)
  {
    const bool jumped_back = jumpedBack(now);
    const bool behind = next_cycle_.isZero() || jumped_back || now - next_cycle_ > period_;
    const ros::Time due_at = next_cycle_.isZero() || jumped_back ? now : next_cycle_;
    next_cycle_ = behind ? now + period_ : next_cycle_ + period_;
    last_cycle_ = now;
    return due_at;
  }
  // Zero before the first cycle.
  const ros::Time& lastCycle() const { return last_cycle_; }
  const ros::Time& nextCycle() const { return next_cycle_; }

private:
  bool jumpedBack(const ros::Time& now) const { return !last_cycle_.isZero() && now < last_cycle_; }

  ros::Duration period_;
  ros::Time last_cycle_;
  ros::Time next_cycle_;
};

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_CYCLE_SCHEDULE_H
