// How long the node's loop may sleep (wall clock) before its next filter cycle
// is due (ROS clock). Under simulated time the two clocks differ by the playback
// rate, and roscpp serves /clock on its internal queue, which never wakes ours:
// the pacer estimates the rate from what it has seen. ROS-free.
#ifndef WHEELCHAIR_LOCALIZATION_ROS_CYCLE_PACER_H
#define WHEELCHAIR_LOCALIZATION_ROS_CYCLE_PACER_H

namespace wheelchair_localization
{
namespace ros_interface
{

class CyclePacer
{
public:
  // A wait short enough to notice the next /clock tick soon, long enough not to spin.
  static constexpr double kMinimumWaitS = 0.0005;
  // Bounds the wait so that a change in the playback rate is noticed within it.
  static constexpr double kMaximumWaitS = 0.1;
  // Wall time over which the simulated clock's rate is measured.
  static constexpr double kRateWindowS = 0.2;

  // Wall seconds to wait for `remaining_ros_s` of ROS time to pass, given the
  // wall and ROS clocks now.
  double wallWaitS(double wall_now_s, double ros_now_s, double remaining_ros_s, bool sim_time);

  // Simulated seconds per wall second as last measured: 0 while paused, negative until measured.
  double simulatedRate() const { return rate_; }

private:
  double anchor_wall_s_ = -1.0;
  double anchor_ros_s_ = -1.0;
  double rate_ = -1.0;
};

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_CYCLE_PACER_H
