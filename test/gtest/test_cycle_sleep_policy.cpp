#include <gtest/gtest.h>

#include <stdexcept>

#include "wheelchair_localization/ros/cycle_sleep_policy.h"

using wheelchair_localization::ros_interface::CycleSleepPolicy;

TEST(CycleSleepPolicy, WallClockSleepsUntilTheCycleWithinTheBound)
{
  const CycleSleepPolicy policy(0.02, 0.05);
  EXPECT_NEAR(policy.sleepUntilCycle(10.0, 10.015), 0.015, 1e-12);
  EXPECT_DOUBLE_EQ(policy.sleepUntilCycle(10.0, 9.99), 0.0);  // overdue: no sleep
  EXPECT_DOUBLE_EQ(policy.sleepUntilCycle(10.0, 11.0), 0.05);  // a slow filter: bounded
}

TEST(CycleSleepPolicy, SimulatedClockHasNoEstimateUntilEnoughCycles)
{
  CycleSleepPolicy policy(0.02, 0.05);
  EXPECT_EQ(policy.sleepBeforeTick(), 0.0);
  policy.recordSimulatedCycle(1.00, 100.00);
  policy.recordSimulatedCycle(1.02, 100.01);
  policy.recordSimulatedCycle(1.04, 100.02);
  EXPECT_EQ(policy.sleepBeforeTick(), 0.0);
  policy.recordSimulatedCycle(1.06, 100.03);
  EXPECT_NEAR(policy.wallPerRosSecond(), 0.5, 1e-9);  // playing at 2x
  // Four fifths of the 10 ms of wall time one 20 ms period takes at 2x.
  EXPECT_NEAR(policy.sleepBeforeTick(), 0.008, 1e-9);
}

TEST(CycleSleepPolicy, RateComesFromSimulatedTimeSoSkippedCyclesDoNotStretchIt)
{
  // Cycles at every other period (a late wake-up skipped one) take twice the wall time
  // for twice the simulated time: the rate, and the sleep, are unchanged.
  CycleSleepPolicy policy(0.02, 0.05);
  const double ros_s[] = { 1.00, 1.02, 1.06, 1.08, 1.12, 1.14 };
  for (double t : ros_s)
  {
    policy.recordSimulatedCycle(t, 100.0 + (t - 1.0) * 0.5);
  }
  EXPECT_NEAR(policy.sleepBeforeTick(), 0.008, 1e-9);
}

TEST(CycleSleepPolicy, PausedClockForgetsTheRate)
{
  CycleSleepPolicy policy(0.02, 0.05);
  for (int i = 0; i < 8; ++i)
  {
    policy.recordSimulatedCycle(1.0 + 0.02 * i, 100.0 + 0.01 * i);
  }
  ASSERT_GT(policy.sleepBeforeTick(), 0.0);
  // Paused for 5 s of wall time, then one more period: not a rate of 250 wall s per ros s.
  policy.recordSimulatedCycle(1.16, 105.08);
  EXPECT_EQ(policy.sleepBeforeTick(), 0.0);
}

TEST(CycleSleepPolicy, ClockJumpBackForgetsTheRate)
{
  CycleSleepPolicy policy(0.02, 0.05);
  for (int i = 0; i < 8; ++i)
  {
    policy.recordSimulatedCycle(1.0 + 0.02 * i, 100.0 + 0.01 * i);
  }
  policy.recordSimulatedCycle(0.5, 100.09);  // a bag restarted with --loop
  EXPECT_EQ(policy.sleepBeforeTick(), 0.0);
}

TEST(CycleSleepPolicy, SlowSimulationIsBounded)
{
  // A simulation at a tenth of real time: one period takes 0.2 s of wall time.
  CycleSleepPolicy policy(0.02, 0.05);
  for (int i = 0; i < 8; ++i)
  {
    policy.recordSimulatedCycle(1.0 + 0.02 * i, 100.0 + 0.2 * i);
  }
  EXPECT_DOUBLE_EQ(policy.sleepBeforeTick(), 0.05);
}

TEST(CycleSleepPolicy, RejectsANonPositivePeriod)
{
  EXPECT_THROW(CycleSleepPolicy(0.0, 0.05), std::invalid_argument);
  EXPECT_THROW(CycleSleepPolicy(0.02, -1.0), std::invalid_argument);
}
