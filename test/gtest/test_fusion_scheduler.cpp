#include <gtest/gtest.h>

#include "wheelchair_localization/filter/fusion_scheduler.h"
#include "scalar_measurement.h"

using namespace wheelchair_localization::filter;

namespace
{

Measurement scalar(double time_s, int sensor, int index, double value, double variance)
{
  return scalarMeasurement(index, value, variance, time_s, sensor);
}

EkfOptions options()
{
  EkfOptions o;
  o.process_noise.covariance_per_s = StateMatrix::Identity() * 0.01;
  o.initial_covariance = StateMatrix::Identity();
  return o;
}

}  // namespace

TEST(FusionScheduler, ProcessesInTimeOrderAndHoldsFutureMeasurements)
{
  FusionScheduler scheduler(options(), SchedulerOptions());
  scheduler.enqueue(scalar(2.0, 0, kVx, 1.0, 0.01));
  scheduler.enqueue(scalar(1.0, 0, kVx, 1.0, 0.01));
  scheduler.enqueue(scalar(5.0, 0, kVx, 1.0, 0.01));
  EXPECT_EQ(scheduler.integrateUpTo(3.0), 2);
  EXPECT_DOUBLE_EQ(scheduler.stateTime(), 2.0);
  EXPECT_EQ(scheduler.queuedCount(), 1u);
  // Initialised at t=1 with vx=1, predicted one second: x ~ 1.
  EXPECT_NEAR(scheduler.filter().state()(kX), 1.0, 1e-3);
}

TEST(FusionScheduler, LateMeasurementIsRejectedAndCountedWithoutSmoothing)
{
  FusionScheduler scheduler(options(), SchedulerOptions());
  scheduler.enqueue(scalar(2.0, 0, kVx, 1.0, 0.01));
  scheduler.integrateUpTo(2.0);
  scheduler.enqueue(scalar(1.5, 1, kX, 5.0, 0.01));
  EXPECT_EQ(scheduler.integrateUpTo(2.1), 0);
  ASSERT_GE(scheduler.sensorCounters().size(), 2u);
  EXPECT_EQ(scheduler.sensorCounters()[1].rejected_late, 1u);
  EXPECT_EQ(scheduler.sensorCounters()[1].fused, 0u);
}

TEST(FusionScheduler, SmoothingFusesLateMeasurementAsIfOnTime)
{
  SchedulerOptions smoothing;
  smoothing.smooth_lagged_data = true;
  smoothing.history_length_s = 10.0;
  FusionScheduler late(options(), smoothing);
  FusionScheduler in_order(options(), SchedulerOptions());

  const Measurement a = scalar(1.0, 0, kVx, 1.0, 0.01);
  const Measurement b = scalar(2.0, 1, kX, 0.5, 0.04);
  const Measurement c = scalar(3.0, 0, kVx, 1.2, 0.01);
  in_order.enqueue(a);
  in_order.enqueue(b);
  in_order.enqueue(c);
  in_order.integrateUpTo(3.0);

  late.enqueue(a);
  late.enqueue(c);
  late.integrateUpTo(3.0);
  late.enqueue(b);
  late.integrateUpTo(3.0);

  EXPECT_EQ(late.rewinds(), 1u);
  EXPECT_LT((late.filter().state() - in_order.filter().state()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((late.filter().covariance() - in_order.filter().covariance()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(late.sensorCounters()[0].fused, 2u);
  EXPECT_EQ(late.sensorCounters()[1].fused, 1u);
}

TEST(FusionScheduler, SmoothingStillRejectsBeyondHistory)
{
  SchedulerOptions smoothing;
  smoothing.smooth_lagged_data = true;
  smoothing.history_length_s = 0.5;
  FusionScheduler scheduler(options(), smoothing);
  scheduler.enqueue(scalar(1.0, 0, kVx, 1.0, 0.01));
  scheduler.enqueue(scalar(3.0, 0, kVx, 1.0, 0.01));
  scheduler.integrateUpTo(3.0);
  scheduler.enqueue(scalar(0.5, 0, kX, 1.0, 0.01));
  scheduler.integrateUpTo(3.0);
  EXPECT_EQ(scheduler.sensorCounters()[0].rejected_late, 1u);
}

TEST(FusionScheduler, SensorTimeoutPredictsToNow)
{
  SchedulerOptions timeout;
  timeout.sensor_timeout_s = 0.1;
  FusionScheduler scheduler(options(), timeout);
  scheduler.enqueue(scalar(1.0, 0, kVx, 2.0, 0.01));
  scheduler.integrateUpTo(1.0);
  scheduler.integrateUpTo(1.05);
  EXPECT_DOUBLE_EQ(scheduler.stateTime(), 1.0);
  scheduler.integrateUpTo(1.5);
  EXPECT_DOUBLE_EQ(scheduler.stateTime(), 1.5);
  EXPECT_NEAR(scheduler.filter().state()(kX), 1.0, 1e-12);
  EXPECT_EQ(scheduler.timeoutPredictions(), 1u);
}

TEST(FusionScheduler, SetStateDropsOlderQueuedMeasurements)
{
  FusionScheduler scheduler(options(), SchedulerOptions());
  scheduler.enqueue(scalar(1.0, 0, kX, 9.0, 0.01));
  scheduler.enqueue(scalar(3.0, 0, kVx, 0.0, 0.01));
  StateVector x = StateVector::Zero();
  x(kX) = -4.0;
  scheduler.setState(x, StateMatrix::Identity() * 0.01, 2.0);
  EXPECT_EQ(scheduler.queuedCount(), 1u);
  scheduler.integrateUpTo(3.0);
  EXPECT_NEAR(scheduler.filter().state()(kX), -4.0, 1e-9);
}
