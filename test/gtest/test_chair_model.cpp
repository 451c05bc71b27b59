// The ChairModel's dispatch of measurements to its models (the wheels' rows, the gyro's yaw rate
// preferred), its row helpers, and late data.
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
  options.wheels.prefer_gyro_yaw_rate = true;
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
