#include "wheelchair_localization/loop/cycle_sleep_policy.h"

#include <algorithm>
#include <stdexcept>

namespace wheelchair_localization
{
namespace loop
{

namespace
{
// Enough arrivals to average out the jitter of single ones.
constexpr std::size_t kRecentArrivals = 16;
constexpr std::size_t kMinimumArrivals = 4;
// Wake this long (in wall periods) after the predicted arrival: enough for the
// jitter of tick arrivals, little added delay for the cycle (1 ms at 2x, 50 Hz).
constexpr double kLateMargin = 0.1;
// A probe wakes this long before the predicted arrival; a probe that still finds
// the tick waiting moves the prediction this much earlier and probes again.
constexpr double kProbeLead = 0.2;
constexpr double kProbeCorrection = 0.3;
// Wakes between probes: a probe costs the second wake-up the others save.
constexpr int kWakesPerProbe = 8;
// A step that took this many times the wall time its simulated advance should
// have is a paused or restarted clock, not the playback rate: forget the
// history rather than learn a slow rate from it.
constexpr double kPauseFactor = 4.0;
}  // namespace

CycleSleepPolicy::CycleSleepPolicy(double period_s, double maximum_sleep_s)
  : period_s_(period_s)
  , maximum_sleep_s_(maximum_sleep_s)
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
  if (recent_.size() < kMinimumArrivals)
  {
    return 0.0;
  }
  const double ros_span_s = recent_.back().ros_time_s - recent_.front().ros_time_s;
  const double wall_span_s = recent_.back().wall_time_s - recent_.front().wall_time_s;
  return ros_span_s > 0.0 && wall_span_s > 0.0 ? wall_span_s / ros_span_s : 0.0;
}

void CycleSleepPolicy::recordSimulatedCycle(double due_s, double ros_time_s, double wall_time_s, TickSeen seen)
{
  // Slept through a whole period: the rate or the arrival was wrong (learnt while the clock
  // was starting, say), and late wake-ups cannot tell by how much. Learn both again from
  // ticks waited for. The same after a jump back.
  const bool overslept = seen == TickSeen::kOnWaking && ros_time_s - due_s >= period_s_;
  const bool jumped_back = !recent_.empty() && ros_time_s < recent_.back().ros_time_s;
  if (overslept || jumped_back)
  {
    recent_.clear();
    has_arrival_ = false;
    probe_again_ = false;
  }
  if (seen == TickSeen::kAfterWaiting)
  {
    // Only arrival times: the times of late wake-ups are later by how late the wake-up
    // was, and a rate learnt from them would put the next wake-ups later still.
    learnRate(ros_time_s, wall_time_s);
  }
  const double wall_period_s = period_s_ * wallPerRosSecond();
  if (wall_period_s <= 0.0)
  {
    has_arrival_ = false;  // no rate, no prediction: start again from a tick seen arriving
    probing_ = false;
    return;
  }
  if (seen == TickSeen::kAfterWaiting)
  {
    // Behind by more than a period, the cycle grid starts again from the tick.
    arrival_ = Arrival{ ros_time_s - due_s > period_s_ ? ros_time_s : due_s, wall_time_s };
    has_arrival_ = true;
  }
  else if (seen == TickSeen::kOnWaking && probing_)
  {
    // Even the early wake-up was late: the ticks come earlier than predicted.
    arrival_.wall_time_s -= kProbeCorrection * wall_period_s;
    probe_again_ = true;
  }
  probing_ = false;
}

void CycleSleepPolicy::learnRate(double ros_time_s, double wall_time_s)
{
  if (!recent_.empty())
  {
    const SeenTick& last = recent_.back();
    const double expected_wall_s = (ros_time_s - last.ros_time_s) * wallPerRosSecond();
    const bool paused = expected_wall_s > 0.0 && wall_time_s - last.wall_time_s > kPauseFactor * expected_wall_s;
    if (ros_time_s <= last.ros_time_s || wall_time_s < last.wall_time_s || paused)
    {
      recent_.clear();
    }
  }
  recent_.push_back(SeenTick{ ros_time_s, wall_time_s });
  if (recent_.size() > kRecentArrivals)
  {
    recent_.pop_front();
  }
}

double CycleSleepPolicy::wakeBeforeTick(double next_due_s, double wall_now_s)
{
  const double wall_per_ros_s = wallPerRosSecond();
  const double wall_period_s = period_s_ * wall_per_ros_s;
  double wake_s = wall_now_s;  // no prediction yet: wait on the socket
  probing_ = false;
  if (has_arrival_ && wall_period_s > 0.0)
  {
    const double predicted_s = arrival_.wall_time_s + (next_due_s - arrival_.due_s) * wall_per_ros_s;
    probing_ = probe_again_ || ++wakes_since_probe_ >= kWakesPerProbe;
    if (probing_)
    {
      wakes_since_probe_ = 0;
      probe_again_ = false;
    }
    wake_s = predicted_s + (probing_ ? -kProbeLead : kLateMargin) * wall_period_s;
  }
  return std::min(wall_now_s + maximum_sleep_s_, std::max(wall_now_s, wake_s));
}

}  // namespace loop
}  // namespace wheelchair_localization
