#include "wheelchair_localization/ros/network_thread_cycles.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include <ros/poll_manager.h>

namespace wheelchair_localization
{
namespace ros_interface
{
using loop::TickSeen;

namespace
{
// The longest the network thread sleeps: what other traffic (a service call, a new
// connection, tf) may have to wait for, and how late a shutdown is noticed.
constexpr double kMaximumSleepS = 0.05;
}  // namespace

NetworkThreadCycles::NetworkThreadCycles(const ros::NodeHandle& nh)
{
  if (ros::Time::isSimTime())
  {
    // The tick itself, read on our queue, is what makes a cycle due.
    clock_.reset(new NetworkThreadClock(nh, &queue_));
  }
}

void NetworkThreadCycles::add(double frequency_hz, Cycle cycle)
{
  if (!(frequency_hz > 0.0))
  {
    throw std::invalid_argument("NetworkThreadCycles: frequency_hz must be > 0");
  }
  const double period_s = 1.0 / frequency_hz;
  nodes_.push_back(NodeCycles{ CycleSchedule(ros::Duration(period_s)), std::move(cycle) });
  if (!sleep_policy_ || period_s < sleep_policy_->periodS())
  {
    lead_ = nodes_.size() - 1;
    sleep_policy_.reset(new loop::CycleSleepPolicy(period_s, kMaximumSleepS));
  }
}

void NetworkThreadCycles::spin()
{
  if (nodes_.empty())
  {
    throw std::logic_error("NetworkThreadCycles::spin: no node's cycles added");
  }
  const boost::signals2::connection network_thread =
      ros::PollManager::instance()->addPollThreadListener([this]() { runBetweenReads(); });
  while (ros::ok())
  {
    // A callback or roscpp's shutdown (which disables the queue) ends the wait at once: the timeout only
    // bounds a wake-up nobody needs, so it is long (a 0.1 s one woke the node ten times a second).
    ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(1.0));
  }
  ros::PollManager::instance()->removePollThreadListener(network_thread);
}

void NetworkThreadCycles::runBetweenReads()
{
  if (!ros::ok())
  {
    return;  // shutting down: publishers and the clock are going away
  }
  queue_.callAvailable();
  // Where roscpp moves ros::Time on its own thread, our tick may be the newer: take the later of the two.
  const ros::Time now = clock_ ? std::max(ros::Time::now(), clock_->latest()) : ros::Time::now();
  bool ran = false;
  bool lead_ran = false;
  ros::Time lead_due;
  for (std::size_t i = 0; i < nodes_.size(); ++i)
  {
    NodeCycles& node = nodes_[i];
    if (!node.schedule.due(now))
    {
      continue;
    }
    node.cycle(now, node.schedule.lastCycle());
    const ros::Time due = node.schedule.ran(now);
    ran = true;
    if (i == lead_)
    {
      lead_ran = true;
      lead_due = due;
    }
  }
  if (ran)
  {
    if (after_cycles_)
    {
      after_cycles_();
    }
    if (!clock_)
    {
      // A cycle that published nothing would otherwise leave the read waiting for traffic, not for us.
      ros::PollManager::instance()->getPollSet().signal();
    }
    else if (lead_ran)
    {
      const double wall_now_s = ros::WallTime::now().toSec();
      sleep_policy_->recordSimulatedCycle(lead_due.toSec(), now.toSec(), wall_now_s, tick_seen_);
      sleep_until_.fromSec(sleep_policy_->wakeBeforeTick(nodes_[lead_].schedule.nextCycle().toSec(), wall_now_s));
      tick_seen_ = TickSeen::kWithoutSleep;
    }
    return;  // no sleep yet: the network thread first sends what the cycles published
  }
  if (clock_)
  {
    // The due tick has to be read off its socket: whether it was there when the sleep
    // ended, or is waited for from here, tells the policy when it arrived.
    const ros::WallTime wall_now = ros::WallTime::now();
    if (wall_now < sleep_until_)
    {
      (sleep_until_ - wall_now).sleep();
      tick_seen_ = TickSeen::kOnWaking;
    }
    else if (tick_seen_ == TickSeen::kOnWaking || tick_seen_ == TickSeen::kWithoutSleep)
    {
      tick_seen_ = TickSeen::kAfterWaiting;
    }
    return;
  }
  ros::Time next_cycle = nodes_.front().schedule.nextCycle();
  for (const NodeCycles& node : nodes_)
  {
    next_cycle = std::min(next_cycle, node.schedule.nextCycle());
  }
  ros::WallDuration(sleep_policy_->sleepUntilCycle(now.toSec(), next_cycle.toSec())).sleep();
  // Without this the read that follows would wait for traffic (up to 0.1 s) instead of
  // taking what arrived during the sleep and handing the due cycle back to us at once.
  ros::PollManager::instance()->getPollSet().signal();
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
