#include "wheelchair_localization/ros/cycle_sleep_policy.h"

#include <algorithm>
#include <stdexcept>

namespace wheelchair_localization
{
namespace ros_interface
{

namespace
{
// Enough cycles to average out the jitter of single tick arrivals.
constexpr std::size_t kRecentCycles = 16;
constexpr std::size_t kMinimumCycles = 4;
// Waking early leaves a little of the interval to wait on the socket; waking
// late would delay the cycle and, were it to span the next tick, skip it. On
// the Jackal bag anything from 0.75 to 0.95 costs the same CPU.
constexpr double kTickFraction = 0.8;
// A step that took this many times the wall time its simulated advance should
// have is a paused or restarted clock, not the playback rate: forget the
// history rather than learn a slow rate from it.
constexpr double kPauseFactor = 4.0;
}  // namespace

CycleSleepPolicy::CycleSleepPolicy(double period_s, double maximum_sleep_s)
  : period_s_(period_s), maximum_sleep_s_(maximum_sleep_s)
{
  if (!(period_s > 0.0) || !(maximum_sleep_s >= 0.0))
  {
    throw std::invalid_argument("CycleSleepPolicy: period_s must be > 0 and maximum_sleep_s >= 0");
  }
}

double CycleSleepPolicy::sleepUntilCycle(double now_s, double next_cycle_s) const
{
  return std::min(maximum_sleep_s_, std::max(0.0, next_cycle_s - now_s));
}

double CycleSleepPolicy::wallPerRosSecond() const
{
  if (recent_.size() < kMinimumCycles)
  {
    return 0.0;
  }
  const double ros_span_s = recent_.back().ros_time_s - recent_.front().ros_time_s;
  const double wall_span_s = recent_.back().wall_time_s - recent_.front().wall_time_s;
  return ros_span_s > 0.0 && wall_span_s > 0.0 ? wall_span_s / ros_span_s : 0.0;
}

void CycleSleepPolicy::recordSimulatedCycle(double ros_time_s, double wall_time_s)
{
  if (!recent_.empty())
  {
    const Cycle& last = recent_.back();
    const double expected_wall_s = (ros_time_s - last.ros_time_s) * wallPerRosSecond();
    const bool paused = expected_wall_s > 0.0 && wall_time_s - last.wall_time_s > kPauseFactor * expected_wall_s;
    if (ros_time_s <= last.ros_time_s || wall_time_s < last.wall_time_s || paused)
    {
      recent_.clear();
    }
  }
  recent_.push_back(Cycle{ ros_time_s, wall_time_s });
  if (recent_.size() > kRecentCycles)
  {
    recent_.pop_front();
  }
}

double CycleSleepPolicy::sleepBeforeTick() const
{
  return std::min(maximum_sleep_s_, kTickFraction * period_s_ * wallPerRosSecond());
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
