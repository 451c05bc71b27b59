#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "wheelchair_localization/loop/cycle_sleep_policy.h"

using wheelchair_localization::loop::CycleSleepPolicy;
using wheelchair_localization::loop::TickSeen;

namespace
{

// 20 ms cycles (50 Hz) played at 2x: 10 ms of wall time per period.
constexpr double kPeriodS = 0.02;
constexpr double kWallPeriodS = 0.01;
constexpr double kMaximumSleepS = 0.05;
constexpr double kLateMarginS = 0.1 * kWallPeriodS;

// Cycles on the grid 1.00, 1.02, ... whose ticks arrive at 100.003 + 0.01 k wall seconds.
double dueS(int k)
{
  return 1.0 + kPeriodS * k;
}
double arrivalS(int k)
{
  return 100.003 + kWallPeriodS * k;
}

double sleepS(CycleSleepPolicy& policy, double next_due_s, double wall_now_s)
{
  return policy.wakeBeforeTick(next_due_s, wall_now_s) - wall_now_s;
}

// Cycles 0..count-1 whose ticks were waited for, as at a start: the rate and an arrival are known.
void startWithArrivals(CycleSleepPolicy& policy, int count = 7)
{
  for (int k = 0; k < count; ++k)
  {
    policy.recordSimulatedCycle(dueS(k), dueS(k), arrivalS(k), TickSeen::kAfterWaiting);
    policy.wakeBeforeTick(dueS(k + 1), arrivalS(k));
  }
}

// What the network thread sees over cycles first..last whose ticks arrive at
// arrival_s(k): it wakes when the policy says; a tick not there yet is waited for.
struct TickRun
{
  int waited = 0;            // woke before the tick: a second wake-up when it came
  int found_waiting = 0;     // woke after it: one wake-up for the cycle
  int skipped = 0;           // cycles slept through: woke after the next cycle's tick too
  double max_delay_s = 0.0;  // of a cycle after its tick's arrival
};

template <typename ArrivalS>
TickRun simulate(CycleSleepPolicy& policy, int first, int last, ArrivalS arrival_s)
{
  TickRun run;
  double wake_s = policy.wakeBeforeTick(dueS(first), arrival_s(first - 1));
  for (int k = first; k <= last; ++k)
  {
    double cycle_s = arrival_s(k);
    if (wake_s < arrival_s(k))
    {
      ++run.waited;
      policy.recordSimulatedCycle(dueS(k), dueS(k), cycle_s, TickSeen::kAfterWaiting);
    }
    else
    {
      ++run.found_waiting;
      cycle_s = wake_s;
      run.max_delay_s = std::max(run.max_delay_s, wake_s - arrival_s(k));
      // The newest tick read is the cycle's time; the grid goes on from it.
      int newest = k;
      while (arrival_s(newest + 1) <= wake_s)
      {
        ++newest;
      }
      policy.recordSimulatedCycle(dueS(k), dueS(newest), cycle_s, TickSeen::kOnWaking);
      run.skipped += newest - k;
      k = newest;
    }
    wake_s = policy.wakeBeforeTick(dueS(k + 1), cycle_s);
  }
  return run;
}

}  // namespace

TEST(CycleSleepPolicy, WallClockSleepsUntilTheCycleWithinTheBound)
{
  const CycleSleepPolicy policy(kPeriodS, kMaximumSleepS);
  EXPECT_NEAR(policy.sleepUntilCycle(10.0, 10.015), 0.015, 1e-12);
  EXPECT_DOUBLE_EQ(policy.sleepUntilCycle(10.0, 9.99), 0.0);   // overdue: no sleep
  EXPECT_DOUBLE_EQ(policy.sleepUntilCycle(10.0, 11.0), 0.05);  // a slow filter: bounded
}

TEST(CycleSleepPolicy, SimulatedClockWaitsOnTheSocketUntilEnoughArrivals)
{
  CycleSleepPolicy policy(kPeriodS, kMaximumSleepS);
  EXPECT_EQ(sleepS(policy, dueS(1), 100.0), 0.0);
  for (int k = 0; k < 3; ++k)
  {
    policy.recordSimulatedCycle(dueS(k), dueS(k), arrivalS(k), TickSeen::kAfterWaiting);
    EXPECT_EQ(sleepS(policy, dueS(k + 1), arrivalS(k)), 0.0) << "cycle " << k;
  }
  policy.recordSimulatedCycle(dueS(3), dueS(3), arrivalS(3), TickSeen::kAfterWaiting);
  EXPECT_NEAR(policy.wallPerRosSecond(), 0.5, 1e-9);  // playing at 2x
  // The next tick is due 10 ms of wall time after the last one arrived: wake a tenth of that later.
  EXPECT_NEAR(policy.wakeBeforeTick(dueS(4), arrivalS(3) + 0.0002), arrivalS(4) + kLateMarginS, 1e-9);
}

TEST(CycleSleepPolicy, RateComesFromSimulatedTimeSoSkippedCyclesDoNotStretchIt)
{
  // Cycles at every other period take twice the wall time for twice the simulated time.
  CycleSleepPolicy policy(kPeriodS, kMaximumSleepS);
  for (int k : { 0, 1, 3, 4, 6, 7 })
  {
    policy.recordSimulatedCycle(dueS(k), dueS(k), arrivalS(k), TickSeen::kAfterWaiting);
  }
  EXPECT_NEAR(policy.wallPerRosSecond(), 0.5, 1e-9);
  EXPECT_NEAR(policy.wakeBeforeTick(dueS(8), arrivalS(7)), arrivalS(8) + kLateMarginS, 1e-9);
}

TEST(CycleSleepPolicy, OneWakeUpPerCycleButForAnEarlyOneEveryEighth)
{
  CycleSleepPolicy policy(kPeriodS, kMaximumSleepS);
  startWithArrivals(policy);
  const TickRun run = simulate(policy, 7, 7 + 63, arrivalS);
  EXPECT_EQ(8, run.waited);
  EXPECT_EQ(56, run.found_waiting);
  // Late wake-ups say only that the tick had come: were their times taken for arrivals,
  // each would be a margin later than the one before.
  EXPECT_NEAR(run.max_delay_s, kLateMarginS, 1e-9);
}

// From cycle 20 on the ticks come step_s of wall time later (earlier, if negative) than the
// ones before. Returns the 64 cycles after the step; checks that some 180 cycles on (once
// the step has left the rate's window of arrivals) the wake-ups are a margin after each
// tick again, with an early one every eighth.
TickRun runThroughAStep(double step_s)
{
  CycleSleepPolicy policy(kPeriodS, kMaximumSleepS);
  startWithArrivals(policy);
  const auto arrival_s = [step_s](int k) { return arrivalS(k) + (k >= 20 ? step_s : 0.0); };
  simulate(policy, 7, 19, arrival_s);
  const TickRun after_step = simulate(policy, 20, 20 + 63, arrival_s);
  simulate(policy, 20 + 64, 199, arrival_s);
  const TickRun settled = simulate(policy, 200, 200 + 63, arrival_s);
  EXPECT_NEAR(settled.max_delay_s, kLateMarginS, 1e-6);
  EXPECT_EQ(8, settled.waited);
  return after_step;
}

TEST(CycleSleepPolicy, FollowsTicksThatComeEarlier)
{
  // The last tick seen arriving was read late, or the clock sped up: late wake-ups cannot
  // tell, the early ones find the tick waiting and move the prediction back.
  const TickRun run = runThroughAStep(-0.005);
  EXPECT_LE(run.max_delay_s, 0.005 + kLateMarginS + 1e-9);
  EXPECT_GE(run.found_waiting, 50) << run.waited << " waited";
}

TEST(CycleSleepPolicy, FollowsTicksThatComeLater)
{
  // The next wake-up is early, and that tick is seen arriving.
  const TickRun run = runThroughAStep(0.005);
  EXPECT_LE(run.max_delay_s, kLateMarginS + 0.002);
  EXPECT_GE(run.found_waiting, 50) << run.waited << " waited";
}

TEST(CycleSleepPolicy, RecoversFromARateLearntWhileTheClockWasStarting)
{
  // The first ticks came at a quarter of the playback rate: the wake-ups predicted from
  // them sleep through cycles, which makes the policy learn the rate again.
  CycleSleepPolicy policy(kPeriodS, kMaximumSleepS);
  const auto arrival_s = [](int k) { return k < 7 ? 100.0 + 4.0 * kWallPeriodS * k : 100.24 + kWallPeriodS * (k - 6); };
  for (int k = 0; k < 7; ++k)
  {
    policy.recordSimulatedCycle(dueS(k), dueS(k), arrival_s(k), TickSeen::kAfterWaiting);
  }
  ASSERT_NEAR(policy.wallPerRosSecond(), 2.0, 1e-9);
  const TickRun recovering = simulate(policy, 7, 7 + 31, arrival_s);
  EXPECT_LE(recovering.skipped, 8);
  EXPECT_NEAR(policy.wallPerRosSecond(), 0.5, 1e-9);
  const TickRun settled = simulate(policy, 40, 40 + 63, arrival_s);
  EXPECT_EQ(0, settled.skipped);
  EXPECT_NEAR(settled.max_delay_s, kLateMarginS, 1e-6);
}

TEST(CycleSleepPolicy, NeverWakesBeforeNowNorSleepsPastTheBound)
{
  CycleSleepPolicy policy(kPeriodS, kMaximumSleepS);
  startWithArrivals(policy, 8);
  // Late already (the cycle took long): no sleep.
  EXPECT_DOUBLE_EQ(policy.wakeBeforeTick(dueS(8), arrivalS(9)), arrivalS(9));
  // A next cycle far ahead (the grid restarted after a pause): bounded.
  EXPECT_NEAR(sleepS(policy, dueS(8) + 10.0, arrivalS(7)), kMaximumSleepS, 1e-9);
}

TEST(CycleSleepPolicy, PausedClockForgetsTheRateAndTheArrival)
{
  CycleSleepPolicy policy(kPeriodS, kMaximumSleepS);
  startWithArrivals(policy, 8);
  ASSERT_GT(sleepS(policy, dueS(8), arrivalS(7)), 0.0);
  // Paused for 5 s of wall time, then one more period: not a rate of 250 wall s per ros s.
  policy.recordSimulatedCycle(dueS(8), dueS(8), arrivalS(8) + 5.0, TickSeen::kAfterWaiting);
  EXPECT_EQ(sleepS(policy, dueS(9), arrivalS(8) + 5.0), 0.0);
}

TEST(CycleSleepPolicy, ClockJumpBackForgetsTheRateAndTheArrival)
{
  CycleSleepPolicy policy(kPeriodS, kMaximumSleepS);
  startWithArrivals(policy, 8);
  policy.recordSimulatedCycle(0.5, 0.5, arrivalS(8), TickSeen::kAfterWaiting);  // a bag restarted with --loop
  EXPECT_EQ(sleepS(policy, 0.52, arrivalS(8)), 0.0);
}

TEST(CycleSleepPolicy, SlowSimulationIsBounded)
{
  // A simulation at a tenth of real time: one period takes 0.2 s of wall time.
  CycleSleepPolicy policy(kPeriodS, kMaximumSleepS);
  for (int k = 0; k < 8; ++k)
  {
    policy.recordSimulatedCycle(dueS(k), dueS(k), 100.0 + 0.2 * k, TickSeen::kAfterWaiting);
  }
  EXPECT_NEAR(sleepS(policy, dueS(8), 101.4), kMaximumSleepS, 1e-9);
}

TEST(CycleSleepPolicy, RejectsANonPositivePeriod)
{
  EXPECT_THROW(CycleSleepPolicy(0.0, 0.05), std::invalid_argument);
  EXPECT_THROW(CycleSleepPolicy(0.02, -1.0), std::invalid_argument);
}
