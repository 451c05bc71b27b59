#include <gtest/gtest.h>

#include "wheelchair_localization/ros/cycle_pacer.h"

using wheelchair_localization::ros_interface::CyclePacer;

TEST(CyclePacer, RealTimeWaitsTheRemainingTimeUpToTheBound)
{
  CyclePacer pacer;
  EXPECT_DOUBLE_EQ(pacer.wallWaitS(10.0, 10.0, 0.02, false), 0.02);
  EXPECT_DOUBLE_EQ(pacer.wallWaitS(10.0, 10.0, 5.0, false), CyclePacer::kMaximumWaitS);
  EXPECT_DOUBLE_EQ(pacer.wallWaitS(10.0, 10.0, -0.01, false), 0.0);
}

TEST(CyclePacer, SimulatedTimeAtFourTimesRealTimeWaitsAQuarter)
{
  CyclePacer pacer;
  EXPECT_LT(pacer.simulatedRate(), 0.0);
  EXPECT_DOUBLE_EQ(pacer.wallWaitS(0.0, 100.0, 0.02, true), 10.0 * CyclePacer::kMinimumWaitS);
  EXPECT_DOUBLE_EQ(pacer.wallWaitS(0.25, 101.0, 0.02, true), 0.005);
  EXPECT_DOUBLE_EQ(pacer.simulatedRate(), 4.0);
  // Between measurements the last rate holds; tiny remainders wait the minimum.
  EXPECT_DOUBLE_EQ(pacer.wallWaitS(0.3, 101.2, 1e-6, true), CyclePacer::kMinimumWaitS);
}

TEST(CyclePacer, PausedClockWaitsTheBoundAndABackwardJumpRestartsTheMeasurement)
{
  CyclePacer pacer;
  pacer.wallWaitS(0.0, 100.0, 0.02, true);
  EXPECT_DOUBLE_EQ(pacer.wallWaitS(0.5, 100.0, 0.02, true), CyclePacer::kMaximumWaitS);
  EXPECT_DOUBLE_EQ(pacer.wallWaitS(0.6, 50.0, 0.02, true), 10.0 * CyclePacer::kMinimumWaitS);
  EXPECT_LT(pacer.simulatedRate(), 0.0);
}
