// The wheelchair model's parts that need no bias state: stillness, the compass consistency gate, and
// the ChairModel's adjustments of measurements (rows, the compass' floor and correlation, late data).
#include <cmath>

#include <gtest/gtest.h>

#include "chair_test_support.h"
#include "scalar_measurement.h"
#include "wheelchair_localization/chair/chair_model.h"
#include "wheelchair_localization/filter/fusion_scheduler.h"

using namespace wheelchair_localization;
using namespace wheelchair_localization::chair_test;
using chair::ChairModel;
using chair::ChairModelOptions;
using filter::Measurement;


TEST(ZeroVelocityDetector, StillOnlyAfterAWholeWindowOfNoMotion)
{
  chair::ZeroVelocityDetector detector(0.5, 0.005, 0.003);
  EXPECT_FALSE(detector.update(0.0, 0.0, 0.0));
  EXPECT_FALSE(detector.update(0.4, 0.001, 0.0));
  EXPECT_TRUE(detector.update(0.5, 0.0, 0.001));
  EXPECT_FALSE(detector.update(0.6, 0.2, 0.0));  // moving again
  EXPECT_FALSE(detector.update(0.7, 0.0, 0.0));
  EXPECT_TRUE(detector.update(1.2, 0.0, 0.0));
}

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

TEST(ChairModel, OdometryGetsTheNonHolonomicRowsAndZeroVelocityWhenStill)
{
  ChairModel model(allOn());
  filter::Ekf ekf(filterFor(allOn()));
  ekf.correct(scalarMeasurement(filter::kX, 0.0, 1.0));
  Measurement moving = twoRows(filter::kVx, 1.0, filter::kVyaw, 0.1, 1e-3, 0.0, kOdometry);
  ASSERT_TRUE(model.adjust(ekf, moving));
  ASSERT_GE(chair::findRow(moving, filter::kVy), 0);
  EXPECT_EQ(moving.values(chair::findRow(moving, filter::kVy)), 0.0);
  EXPECT_EQ(moving.covariance(chair::findRow(moving, filter::kVy), chair::findRow(moving, filter::kVy)), 1e-4);
  EXPECT_EQ(moving.values(chair::findRow(moving, filter::kVx)), 1.0);  // the measured rows are untouched
  Measurement still;
  for (int i = 0; i <= 6; ++i)
  {
    still = twoRows(filter::kVx, 0.0, filter::kVyaw, 0.0, 1e-3, 1.0 + 0.1 * i, kOdometry);
    ASSERT_TRUE(model.adjust(ekf, still));
  }
  EXPECT_TRUE(model.status(1.6).stationary);
  EXPECT_EQ(still.covariance(chair::findRow(still, filter::kVyaw), chair::findRow(still, filter::kVyaw)), 1e-6);
  EXPECT_EQ(model.status(1.6).zero_velocity_updates, 2u);  // at 1.5 s and 1.6 s, a window after 1.0 s
}

TEST(ChairModel, RowHelpersKeepTheOtherRowsAndTheirCovariance)
{
  Measurement m = twoRows(filter::kX, 1.0, filter::kY, 2.0, 4.0, 0.0, kGps);
  m.covariance(0, 1) = m.covariance(1, 0) = 0.5;
  chair::setRow(m, filter::kYaw, 0.3, 0.01);
  ASSERT_EQ(m.size(), 3);
  EXPECT_EQ(m.covariance(0, 1), 0.5);
  chair::removeRow(m, 0);
  ASSERT_EQ(m.size(), 2);
  EXPECT_EQ(m.state_indices[0], filter::kY);
  EXPECT_EQ(m.values(1), 0.3);
  EXPECT_EQ(m.covariance(0, 0), 4.0);
  EXPECT_EQ(m.covariance(0, 1), 0.0);
}

TEST(ChairModel, TheGyroYawRateReplacesTheWheelsButStillnessIsStillSeen)
{
  ChairModelOptions options = allOn();
  options.prefer_gyro_yaw_rate = true;
  ChairModel model(options);
  filter::Ekf ekf(filterFor(options));
  ekf.correct(scalarMeasurement(filter::kX, 0.0, 1.0));
  // Turning on the spot: no forward speed, but a yaw rate: not still, and the wheels' yaw rate is dropped.
  for (int i = 0; i <= 10; ++i)
  {
    Measurement gyro = scalarMeasurement(filter::kVyaw, 0.5, 1e-5, 0.1 * i, kImu);
    ASSERT_TRUE(model.adjust(ekf, gyro));
    Measurement turning = twoRows(filter::kVx, 0.0, filter::kVyaw, 0.5, 1e-3, 0.1 * i, kOdometry);
    ASSERT_TRUE(model.adjust(ekf, turning));
    EXPECT_LT(chair::findRow(turning, filter::kVyaw), 0);
    EXPECT_GE(chair::findRow(turning, filter::kVx), 0);
  }
  EXPECT_FALSE(model.status(1.0).stationary);
  EXPECT_FALSE(model.status(1.0).imu_silent);
}

TEST(ChairModel, ALateFixIsMovedAlongByTheFiltersVelocity)
{
  ChairModelOptions options = allOn();
  ChairModel model(options);
  filter::FusionScheduler scheduler(filterFor(options), filter::SchedulerOptions());
  // The chair heads north (yaw 90 deg) at 1.5 m/s.
  filter::StateVector state = filter::StateVector::Zero();
  state(filter::kYaw) = M_PI / 2;
  state(filter::kVx) = 1.5;
  scheduler.setState(state, filter::StateMatrix::Identity() * 1e-4, 10.0);
  Measurement fix = twoRows(filter::kX, 0.0, filter::kY, 0.0, 4.0, 9.8, kGps);
  ASSERT_TRUE(model.bringForward(scheduler.filter(), fix, 10.0));
  EXPECT_NEAR(fix.values(0), 0.0, 1e-9);
  EXPECT_NEAR(fix.values(1), 0.3, 1e-9);  // 0.2 s late, 1.5 m/s north
  // Wheel speeds are fused at the state time when a little late (0.05 s), not when 0.2 s late; IMU
  // samples up to 0.25 s late, the yaw moved along by the filter's yaw rate.
  Measurement wheels = scalarMeasurement(filter::kVx, 1.0, 1e-3, 9.8, kOdometry);
  EXPECT_FALSE(model.bringForward(scheduler.filter(), wheels, 10.0));
  wheels.time_s = 9.95;
  EXPECT_TRUE(model.bringForward(scheduler.filter(), wheels, 10.0));
  EXPECT_EQ(model.status(10.0).odometry_restated, 1u);
  Measurement imu = scalarMeasurement(filter::kVyaw, 0.1, 1e-3, 9.95, kImu);
  EXPECT_TRUE(model.bringForward(scheduler.filter(), imu, 10.0));
  EXPECT_DOUBLE_EQ(imu.values(0), 0.1);  // a rate is a rate
  filter::StateVector turning = state;
  turning(filter::kVyaw) = 0.5;
  scheduler.setState(turning, filter::StateMatrix::Identity() * 1e-4, 10.0);
  Measurement compass = scalarMeasurement(filter::kYaw, 1.0, 1e-3, 9.8, kImu);
  ASSERT_TRUE(model.bringForward(scheduler.filter(), compass, 10.0));
  EXPECT_NEAR(compass.values(0), 1.0 + 0.5 * 0.2, 1e-12);
  compass.time_s = 9.7;
  EXPECT_FALSE(model.bringForward(scheduler.filter(), compass, 10.0));
  EXPECT_EQ(model.status(10.0).imu_restated, 2u);

  // Through the scheduler: with a limit, the late fix is moved along and fused; without one it is
  // corrected without prediction, as robot_localization does, where it pulls the chair back south.
  double north_m[2];
  for (double limit : { 0.0, 0.5 })
  {
    filter::SchedulerOptions scheduler_options;
    scheduler_options.late_measurement_limit_s = limit;
    filter::FusionScheduler late(filterFor(options), scheduler_options);
    ChairModel fresh(options);
    late.setAdjuster(&fresh);
    late.setState(state, filter::StateMatrix::Identity() * 1e-4, 9.5);
    late.enqueue(scalarMeasurement(filter::kVx, 1.5, 1e-4, 10.0, kOdometry));
    late.integrateUpTo(10.0);
    late.enqueue(twoRows(filter::kX, 0.0, filter::kY, 0.0, 4.0, 9.8, kGps));
    late.integrateUpTo(10.0);
    const filter::SensorCounters& counters = late.sensorCounters()[kGps];
    EXPECT_EQ(counters.fused, 1u);
    EXPECT_EQ(counters.corrected_late, limit > 0.0 ? 0u : 1u);
    EXPECT_DOUBLE_EQ(late.stateTime(), 10.0);
    north_m[limit > 0.0 ? 1 : 0] = late.filter().state()(filter::kY);
  }
  EXPECT_LT(north_m[0], north_m[1]);
}

// A model with only the IMU's compass options set (a floor, a correlation time), and a planar filter already
// started.
struct CompassOnly
{
  CompassOnly(double std_floor_rad, double correlation_time_s)
    : model(options(std_floor_rad, correlation_time_s)), ekf(planarOptions())
  {
    ekf.correct(scalarMeasurement(filter::kX, 0.0, 1.0));
  }
  static ChairModelOptions options(double std_floor_rad, double correlation_time_s)
  {
    ChairModelOptions o;
    o.imu_sensor_id = kImu;
    o.compass_std_floor_rad = std_floor_rad;
    o.compass_correlation_time_s = correlation_time_s;
    return o;
  }
  ChairModel model;
  filter::Ekf ekf;
};

TEST(ChairModel, TheCompassIsFusedWithAtLeastItsFloorButKeepsALargerVariance)
{
  CompassOnly fixture(0.15, 0.0);
  ChairModel& model = fixture.model;
  const filter::Ekf& ekf = fixture.ekf;
  // The device's clean-field accuracy (0.5 degrees) is raised to the floor, the yaw itself is kept.
  Measurement compass = scalarMeasurement(filter::kYaw, 0.3, std::pow(0.0087, 2), 0.0, kImu);
  ASSERT_TRUE(model.adjust(ekf, compass));
  const int row = chair::findRow(compass, filter::kYaw);
  ASSERT_GE(row, 0);
  EXPECT_DOUBLE_EQ(0.3, compass.values(row));
  EXPECT_DOUBLE_EQ(0.15 * 0.15, compass.covariance(row, row));
  // A device that already reports worse than the floor keeps its own variance.
  Measurement poor = scalarMeasurement(filter::kYaw, 0.3, 0.04, 1.0, kImu);
  ASSERT_TRUE(model.adjust(ekf, poor));
  EXPECT_DOUBLE_EQ(0.04, poor.covariance(chair::findRow(poor, filter::kYaw), chair::findRow(poor, filter::kYaw)));
}

TEST(ChairModel, ACompassSampleRepeatingTheLastStampAddsNothingToACorrelatedHeading)
{
  CompassOnly fixture(0.0, 5.0);
  ChairModel& model = fixture.model;
  const filter::Ekf& ekf = fixture.ekf;
  const double variance = 0.01;
  Measurement first = twoRows(filter::kYaw, 0.3, filter::kVyaw, 0.0, variance, 1.0, kImu);
  ASSERT_TRUE(model.adjust(ekf, first));
  const int first_row = chair::findRow(first, filter::kYaw);
  EXPECT_DOUBLE_EQ(variance, first.covariance(first_row, first_row));
  // A burst stamped on arrival: the same stamp again. The yaw row goes, the gyro's rate stays.
  Measurement repeat = twoRows(filter::kYaw, 0.3, filter::kVyaw, 0.0, variance, 1.0, kImu);
  ASSERT_TRUE(model.adjust(ekf, repeat));
  EXPECT_LT(chair::findRow(repeat, filter::kYaw), 0);
  EXPECT_GE(chair::findRow(repeat, filter::kVyaw), 0);
  EXPECT_EQ(1u, model.status(1.0).compass_repeats_skipped);
  // The next stamp, 20 ms on, is inflated by the correlation time over its interval, as always.
  Measurement next = twoRows(filter::kYaw, 0.3, filter::kVyaw, 0.0, variance, 1.02, kImu);
  ASSERT_TRUE(model.adjust(ekf, next));
  const int row = chair::findRow(next, filter::kYaw);
  ASSERT_GE(row, 0);
  EXPECT_NEAR(variance * 5.0 / 0.02, next.covariance(row, row), 1e-9);
}
