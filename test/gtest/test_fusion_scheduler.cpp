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
  // Three sensors, each in order on its own, arriving out of order with each other.
  scheduler.enqueue(scalar(2.0, 0, kVx, 1.0, 0.01));
  scheduler.enqueue(scalar(1.0, 1, kVx, 1.0, 0.01));
  scheduler.enqueue(scalar(5.0, 2, kVx, 1.0, 0.01));
  EXPECT_EQ(scheduler.integrateUpTo(3.0), 2);
  EXPECT_DOUBLE_EQ(scheduler.stateTime(), 2.0);
  EXPECT_EQ(scheduler.queuedCount(), 1u);
  // Initialised at t=1 with vx=1, predicted one second: x ~ 1.
  EXPECT_NEAR(scheduler.filter().state()(kX), 1.0, 1e-3);
}

TEST(FusionScheduler, LateMeasurementIsCorrectedWithoutPredictionAsRobotLocalizationDoes)
{
  // robot_localization's FilterBase::processMeasurement: a measurement older than the state
  // predicts nothing (time does not run backwards) and corrects the current state.
  FusionScheduler scheduler(options(), SchedulerOptions());
  scheduler.enqueue(scalar(1.0, 0, kVx, 1.0, 0.01));
  scheduler.enqueue(scalar(2.0, 0, kVx, 1.0, 0.01));
  scheduler.integrateUpTo(2.0);
  Ekf expected = scheduler.filter();
  const Measurement late = scalar(1.5, 1, kX, 5.0, 0.01);
  expected.correct(late);

  scheduler.enqueue(late);
  EXPECT_EQ(scheduler.integrateUpTo(2.1), 1);
  ASSERT_GE(scheduler.sensorCounters().size(), 2u);
  EXPECT_EQ(scheduler.sensorCounters()[1].fused, 1u);
  EXPECT_EQ(scheduler.sensorCounters()[1].corrected_late, 1u);
  EXPECT_DOUBLE_EQ(scheduler.stateTime(), 2.0);  // the state's time stays where it was
  EXPECT_LT((scheduler.filter().state() - expected.state()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((scheduler.filter().covariance() - expected.covariance()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_GT(scheduler.filter().state()(kX), 2.0);  // pulled towards 5 m
}

TEST(FusionScheduler, AMeasurementOlderThanItsOwnSensorsPreviousIsRejected)
{
  FusionScheduler scheduler(options(), SchedulerOptions());
  scheduler.enqueue(scalar(2.0, 0, kVx, 1.0, 0.01));
  scheduler.enqueue(scalar(2.0, 0, kVyaw, 0.1, 0.01));  // another part of the same message: kept
  scheduler.enqueue(scalar(1.0, 0, kVx, 9.0, 0.01));    // out of order on its own topic: dropped
  scheduler.enqueue(scalar(1.0, 1, kX, 0.0, 0.01));     // another sensor may be behind
  EXPECT_EQ(scheduler.sensorCounters()[0].received, 3u);
  EXPECT_EQ(scheduler.sensorCounters()[0].rejected_out_of_order, 1u);
  EXPECT_EQ(scheduler.sensorCounters()[1].rejected_out_of_order, 0u);
  EXPECT_EQ(scheduler.queuedCount(), 3u);
}

TEST(FusionScheduler, MeasurementsOlderThanTheLastSetPoseAreRejected)
{
  FusionScheduler scheduler(options(), SchedulerOptions());
  scheduler.setState(StateVector::Zero(), StateMatrix::Identity(), 5.0);
  scheduler.enqueue(scalar(4.0, 0, kX, 9.0, 0.01));
  scheduler.enqueue(scalar(5.5, 0, kX, 1.0, 0.01));
  EXPECT_EQ(scheduler.sensorCounters()[0].rejected_before_set_pose, 1u);
  EXPECT_EQ(scheduler.integrateUpTo(6.0), 1);
}

TEST(FusionScheduler, AfterTheClockJumpsBackTheEstimateIsKeptAtTheNewTime)
{
  FusionScheduler scheduler(options(), SchedulerOptions());
  scheduler.enqueue(scalar(100.0, 0, kVx, 1.0, 0.01));
  scheduler.enqueue(scalar(101.0, 0, kVx, 1.0, 0.01));
  scheduler.enqueue(scalar(102.0, 0, kVx, 1.0, 0.01));  // queued beyond now, from the old times
  scheduler.integrateUpTo(101.0);
  const double x_m = scheduler.filter().state()(kX);
  scheduler.restampState(50.0, 101.0);
  EXPECT_DOUBLE_EQ(scheduler.stateTime(), 50.0);
  EXPECT_EQ(scheduler.queuedCount(), 0u);
  EXPECT_DOUBLE_EQ(scheduler.filter().state()(kX), x_m);
  // A message of the old times still in flight: rejected, or it would hold the sensor back until 101 s.
  scheduler.enqueue(scalar(101.0, 0, kVx, 1.0, 0.01));
  EXPECT_EQ(scheduler.sensorCounters()[0].rejected_from_before_clock_jump, 1u);
  EXPECT_EQ(scheduler.queuedCount(), 0u);
  // The same sensor at the new times is in order again, and the chair moves on from where it was.
  scheduler.integrateUpTo(50.9);
  scheduler.enqueue(scalar(51.0, 0, kVx, 1.0, 0.01));
  EXPECT_EQ(scheduler.integrateUpTo(51.0), 1);
  EXPECT_EQ(scheduler.sensorCounters()[0].rejected_out_of_order, 0u);
  EXPECT_NEAR(scheduler.filter().state()(kX), x_m + 1.0, 1e-3);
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

TEST(FusionScheduler, SmoothingBeyondTheHistoryCorrectsWithoutPrediction)
{
  SchedulerOptions smoothing;
  smoothing.smooth_lagged_data = true;
  smoothing.history_length_s = 0.5;
  FusionScheduler scheduler(options(), smoothing);
  scheduler.enqueue(scalar(1.0, 0, kVx, 1.0, 0.01));
  scheduler.enqueue(scalar(3.0, 0, kVx, 1.0, 0.01));
  scheduler.integrateUpTo(3.0);
  scheduler.enqueue(scalar(0.5, 1, kX, 1.0, 0.01));
  EXPECT_EQ(scheduler.integrateUpTo(3.0), 1);
  EXPECT_EQ(scheduler.rewinds(), 0u);
  EXPECT_EQ(scheduler.rewindsBeyondHistory(), 1u);
  EXPECT_EQ(scheduler.sensorCounters()[1].corrected_late, 1u);
  EXPECT_DOUBLE_EQ(scheduler.stateTime(), 3.0);
  // Recorded at the state's time: a later rewind still finds its history in time order.
  scheduler.enqueue(scalar(3.5, 0, kVx, 1.0, 0.01));
  scheduler.integrateUpTo(3.5);
  scheduler.enqueue(scalar(3.2, 1, kX, 3.2, 0.01));
  scheduler.integrateUpTo(3.5);
  EXPECT_EQ(scheduler.rewinds(), 1u);
  EXPECT_EQ(scheduler.sensorCounters()[1].fused, 2u);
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

TEST(FusionScheduler, EachSensorsNisIsSummedWithItsDegreesOfFreedom)
{
  FusionScheduler scheduler(options(), SchedulerOptions());
  scheduler.enqueue(scalar(1.0, 0, kVx, 1.0, 0.01));  // initialises: no NIS
  Measurement twist = scalar(2.0, 0, kVx, 1.2, 0.01);
  twist.state_indices[1] = kVyaw;
  twist.values.conservativeResize(2);
  twist.values(1) = 0.1;
  twist.covariance = MeasurementMatrix::Identity(2, 2) * 0.01;
  scheduler.enqueue(twist);
  scheduler.enqueue(scalar(3.0, 1, kX, 2.0, 0.5));
  scheduler.integrateUpTo(3.0);
  const SensorCounters& wheels = scheduler.sensorCounters()[0];
  const SensorCounters& fix = scheduler.sensorCounters()[1];
  EXPECT_EQ(wheels.nis_count, 1u);
  EXPECT_EQ(wheels.nis_rows, 2u);
  EXPECT_EQ(fix.nis_rows, 1u);
  EXPECT_GT(wheels.nis_sum, 0.0);
  EXPECT_DOUBLE_EQ(fix.nis_sum, fix.last_nis);
}
