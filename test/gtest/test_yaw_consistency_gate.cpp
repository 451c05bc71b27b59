// The compass against the integrated gyro: what is a disturbance and what is not.
#include <cmath>

#include <gtest/gtest.h>

#include "wheelchair_localization/chair/yaw_consistency_gate.h"

using namespace wheelchair_localization;

TEST(YawConsistencyGate, AcceptsAYawThatFollowsTheGyroAndStopsADriftingOne)
{
  chair::YawConsistencyGate gate(2.0, 10.83, 1.2e-7, 0.0, 2.0);
  const double variance = std::pow(0.2 * M_PI / 180.0, 2);
  double yaw = 0.0;
  // Turning at 0.3 rad/s, compass and gyro agree.
  for (int i = 0; i <= 300; ++i)
  {
    const double t = i * 0.01;
    gate.addRate(t, 0.3);
    yaw = 0.3 * t;
    EXPECT_TRUE(gate.accept(t, yaw, variance, variance, 0.0, yaw, 1e-4)) << t;
  }
  // Standing still by a steel door: the compass swings 10 degrees in a second, the gyro says nothing.
  bool stopped = false;
  for (int i = 1; i <= 100; ++i)
  {
    const double t = 3.0 + i * 0.01;
    gate.addRate(t, 0.0);
    stopped |= !gate.accept(t, yaw + (10.0 * M_PI / 180.0) * i / 100.0, variance, variance, 0.0, yaw, 1e-4);
  }
  EXPECT_TRUE(stopped);
  EXPECT_TRUE(gate.disturbed());
  EXPECT_EQ(gate.disturbances(), 1u);
  // The compass comes back to the true yaw and holds: accepted again after a window.
  bool back = false;
  for (int i = 1; i <= 400; ++i)
  {
    const double t = 4.0 + i * 0.01;
    gate.addRate(t, 0.0);
    back = gate.accept(t, yaw, variance, variance, 0.0, yaw, 1e-4);
  }
  EXPECT_TRUE(back);
  EXPECT_FALSE(gate.disturbed());
}

TEST(YawConsistencyGate, AGapInTheGyroRatesRestartsTheWindowInsteadOfFlaggingTheCompass)
{
  chair::YawConsistencyGate gate(2.0, 10.83, 1.2e-7, 0.0, 2.0);
  const double variance = std::pow(0.2 * M_PI / 180.0, 2);
  // Still for 3 s, then a 0.3 s gap in the rates (a dropout) in which the chair turned 20 degrees;
  // the compass saw the turn. Integrating across the gap would miss it and flag the compass.
  for (int i = 0; i <= 300; ++i)
  {
    gate.addRate(i * 0.01, 0.0);
    EXPECT_TRUE(gate.accept(i * 0.01, 0.0, variance, variance, 0.0, 0.0, 1e-4));
  }
  const double turned = 20.0 * M_PI / 180.0;
  for (int i = 0; i <= 200; ++i)
  {
    const double t = 3.3 + i * 0.01;
    gate.addRate(t, 0.0);
    EXPECT_TRUE(gate.accept(t, turned, variance, variance, 0.0, turned, 1e-4)) << t;
  }
  EXPECT_EQ(gate.rateGaps(), 1u);
  EXPECT_EQ(gate.disturbances(), 0u);
}

// Driving past what turns an undisturbed field by a few degrees (the local deviation): the compass
// swings by 2 x 5 degrees within a window, as the randomized worlds' outdoor fields do. Not steel.
TEST(YawConsistencyGate, APlaceToPlaceDeviationOfACleanFieldIsNotADisturbance)
{
  const double deviation = 3.0 * M_PI / 180.0;
  chair::YawConsistencyGate gate(5.0, 10.83, 1.2e-7, deviation * deviation, 30.0);
  const double variance = std::pow(0.2 * M_PI / 180.0, 2);
  for (int i = 0; i <= 1000; ++i)
  {
    const double t = i * 0.01;
    gate.addRate(t, 0.0);
    const double swing = 5.0 * M_PI / 180.0 * std::sin(2.0 * M_PI * t / 5.0);  // +-5 deg every 2.5 s
    EXPECT_TRUE(gate.accept(t, swing, variance, variance, 0.0, 0.0, 1e-4)) << t;
  }
  EXPECT_EQ(gate.disturbances(), 0u);
  // Steel: 30 degrees within a second is far beyond it.
  bool stopped = false;
  for (int i = 1; i <= 100; ++i)
  {
    const double t = 10.0 + i * 0.01;
    gate.addRate(t, 0.0);
    stopped |= !gate.accept(t, (30.0 * M_PI / 180.0) * i / 100.0, variance, variance, 0.0, 0.0, 1e-4);
  }
  EXPECT_TRUE(stopped);
}

// A gyro whose bias is not learnt yet (no standstill): over a 5 s window its 0.3 deg/s turn-on bias is
// 1.5 degrees between compass and gyro. With the bias' uncertainty in the test that is no disturbance;
// without it (the gate before), it was one.
TEST(YawConsistencyGate, AGyroBiasWithinItsUncertaintyIsNotADisturbance)
{
  const double bias = 0.3 * M_PI / 180.0;
  const double bias_std = 0.01;  // gyro_bias_initial_std (rad/s)
  const double jitter = std::pow(0.05 * M_PI / 180.0, 2);
  chair::YawConsistencyGate with_bias(5.0, 10.83, 1.2e-7, 0.0, 30.0);
  chair::YawConsistencyGate without(5.0, 10.83, 1.2e-7, 0.0, 30.0);
  for (int i = 0; i <= 2000; ++i)
  {
    const double t = i * 0.01;
    with_bias.addRate(t, bias);  // the chair stands still; the gyro says it turns at its bias
    without.addRate(t, bias);
    with_bias.accept(t, 0.0, jitter, jitter, bias_std * bias_std, 0.0, 1e-4);
    without.accept(t, 0.0, jitter, jitter, 0.0, 0.0, 1e-4);
  }
  EXPECT_EQ(with_bias.disturbances(), 0u);
  EXPECT_EQ(without.disturbances(), 1u);
}
