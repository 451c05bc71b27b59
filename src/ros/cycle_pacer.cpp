#include "wheelchair_localization/ros/cycle_pacer.h"

#include <algorithm>

namespace wheelchair_localization
{
namespace ros_interface
{

constexpr double CyclePacer::kMinimumWaitS;
constexpr double CyclePacer::kMaximumWaitS;
constexpr double CyclePacer::kRateWindowS;

double CyclePacer::wallWaitS(double wall_now_s, double ros_now_s, double remaining_ros_s, bool sim_time)
{
  if (remaining_ros_s <= 0.0)
  {
    return 0.0;
  }
  if (!sim_time)
  {
    return std::min(remaining_ros_s, kMaximumWaitS);
  }
  const bool clock_jumped_back = ros_now_s < anchor_ros_s_;
  if (anchor_wall_s_ < 0.0 || clock_jumped_back)
  {
    anchor_wall_s_ = wall_now_s;
    anchor_ros_s_ = ros_now_s;
    rate_ = -1.0;
  }
  else if (wall_now_s - anchor_wall_s_ >= kRateWindowS)
  {
    rate_ = (ros_now_s - anchor_ros_s_) / (wall_now_s - anchor_wall_s_);
    anchor_wall_s_ = wall_now_s;
    anchor_ros_s_ = ros_now_s;
  }
  if (rate_ < 0.0)
  {
    return 10.0 * kMinimumWaitS;  // rate not measured yet: look again soon
  }
  if (rate_ == 0.0)
  {
    return kMaximumWaitS;  // clock paused
  }
  return std::max(kMinimumWaitS, std::min(kMaximumWaitS, remaining_ros_s / rate_));
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
