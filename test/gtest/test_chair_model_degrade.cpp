// The wheelchair model when a sensor it relies on falls silent (or never speaks), and when the
// filter restarts: it degrades and says so, and resets with the filter.
#include <gtest/gtest.h>

#include <cmath>

#include "chair_test_support.h"
#include "wheelchair_localization/filter/fusion_scheduler.h"

using namespace wheelchair_localization;
using namespace wheelchair_localization::chair_test;
using chair::ChairModel;
using chair::ChairModelOptions;
using filter::Measurement;

namespace
{

ChairModelOptions preferGyro()
{
  ChairModelOptions options = allOn();
  options.wheels.prefer_gyro_yaw_rate = true;
  options.imu_timeout_s = 0.25;  // the times below are chosen around it
  return options;
}

bool wheelYawRateKept(ChairModel& model, const filter::Ekf& ekf, double time_s)
{
  Measurement wheels = twoRows(filter::kVx, 1.0, filter::kVyaw, 0.3, 1e-3, time_s, kOdometry);
  EXPECT_TRUE(model.adjust(ekf, wheels));
  return chair::findRow(wheels, filter::kVyaw) >= 0;
}

filter::Ekf initialisedFilter(const ChairModelOptions& options)
{
  filter::Ekf ekf(filterFor(options));
  ekf.correct(scalarMeasurement(filter::kX, 0.0, 1.0));
  return ekf;
}

}  // namespace

TEST(ChairModelDegrade, WithoutAGyroTheWheelsYawRateIsFusedDespitePreferGyroYawRate)
{
  ChairModel model(preferGyro());
  const filter::Ekf ekf = initialisedFilter(model.options());
  // No IMU has ever spoken: the wheels' yaw rate is the only one there is.
  EXPECT_TRUE(wheelYawRateKept(model, ekf, 0.0));
  // The gyro speaks: its rate is preferred.
  for (int i = 1; i <= 10; ++i)
  {
    Measurement gyro = scalarMeasurement(filter::kVyaw, 0.3, 1e-5, 0.01 * i, kImu);
    ASSERT_TRUE(model.adjust(ekf, gyro));
  }
  EXPECT_FALSE(wheelYawRateKept(model, ekf, 0.1));
  EXPECT_FALSE(wheelYawRateKept(model, ekf, 0.1 + model.options().imu_timeout_s));
  EXPECT_FALSE(model.status(0.3).imu_silent);
  // It falls silent (unplugged, or its transform lost): past the timeout the wheels' rate is back.
  EXPECT_TRUE(wheelYawRateKept(model, ekf, 0.1 + model.options().imu_timeout_s + 0.02));
  EXPECT_TRUE(model.status(0.5).imu_silent);
  EXPECT_EQ(model.status(0.5).wheel_yaw_rates_fused_for_silent_imu, 2u);
  // An orientation sample alone is no gyro.
  Measurement compass = scalarMeasurement(filter::kYaw, 0.0, 1e-4, 0.6, kImu);
  model.adjust(ekf, compass);
  EXPECT_TRUE(wheelYawRateKept(model, ekf, 0.6));
  // The gyro returns: preferred again.
  Measurement gyro = scalarMeasurement(filter::kVyaw, 0.3, 1e-5, 0.7, kImu);
  ASSERT_TRUE(model.adjust(ekf, gyro));
  EXPECT_FALSE(wheelYawRateKept(model, ekf, 0.7));
  EXPECT_FALSE(model.status(0.7).imu_silent);
}

TEST(ChairModelDegrade, WithoutWheelOdometryTheChairIsNotKnownStillAndTheGyroBiasIsNotLearnt)
{
  ChairModelOptions options = allOn();
  options.compass.magnetic_disturbance_rejection = options.gps.gps_bias_estimation = false;
  ChairModel model(options);
  filter::FusionScheduler scheduler(filterFor(options), filter::SchedulerOptions());
  scheduler.setAdjuster(&model);
  // Parked for a second with an unbiased gyro: still by the wheels.
  parkWithBiasedGyro(scheduler, 0.0, 1.0);
  ASSERT_TRUE(model.status(1.0).stationary);
  // The encoders fall silent while the gyro reads 0.2 rad/s: the chair may have driven off (turned on the
  // spot), so nothing pins its yaw rate and the rates are taken for a turn, not for the bias.
  for (int i = 1; i <= 200; ++i)
  {
    const double t = 1.0 + 0.01 * i;
    scheduler.enqueue(scalarMeasurement(filter::kVyaw, 0.2, 0.0035 * 0.0035, t, kImu));
    scheduler.integrateUpTo(t);
  }
  const chair::ChairModelStatus silent = model.status(3.0);
  EXPECT_TRUE(silent.odometry_silent);
  EXPECT_FALSE(silent.stationary);
  EXPECT_LT(std::abs(silent.gyro_bias_radps[2]), 0.01);  // within its 0.01 rad/s prior: not taught 0.2
  EXPECT_NEAR(scheduler.filter().state()(filter::kVyaw), 0.2, 0.02);
  // When they return still, stillness must last a whole window again.
  scheduler.enqueue(twoRows(filter::kVx, 0.0, filter::kVyaw, 0.0, 1e-3, 3.01, kOdometry));
  scheduler.integrateUpTo(3.01);
  EXPECT_FALSE(model.status(3.01).stationary);
  EXPECT_FALSE(model.status(3.01).odometry_silent);
}

TEST(ChairModelDegrade, ASilentOrAbsentGpsIsReportedAfterItsTimeout)
{
  ChairModel model(allOn());
  const filter::Ekf ekf = initialisedFilter(model.options());
  Measurement wheels = twoRows(filter::kVx, 1.0, filter::kVyaw, 0.0, 1e-3, 10.0, kOdometry);
  ASSERT_TRUE(model.adjust(ekf, wheels));
  // Before any measurement nothing is silent yet; a GPS that never speaks is, after its timeout.
  EXPECT_FALSE(model.status(10.0).gps_silent);
  EXPECT_TRUE(model.status(10.0 + model.options().gps_timeout_s + 0.1).gps_silent);
  Measurement fix = twoRows(filter::kX, 0.0, filter::kY, 0.0, 4.0, 14.0, kGps);
  model.adjust(ekf, fix);
  EXPECT_FALSE(model.status(15.0).gps_silent);
  EXPECT_TRUE(model.status(14.0 + model.options().gps_timeout_s + 0.1).gps_silent);
}

TEST(ChairModelDegrade, TheModelResetsWithTheFilterAndKeepsWhatItLearntWhenOnlyTheClockJumps)
{
  for (bool only_the_clock : { false, true })
  {
    ChairModel model(allOn());
    filter::FusionScheduler scheduler(filterFor(allOn()), filter::SchedulerOptions());
    scheduler.setAdjuster(&model);
    // A parked chair whose gyro reads 0.01 rad/s: the model learns the bias.
    for (int i = 0; i <= 300; ++i)
    {
      const double t = 100.0 + 0.01 * i;
      scheduler.enqueue(scalarMeasurement(filter::kVyaw, 0.01, 0.0035 * 0.0035, t, kImu));
      if (i % 2 == 0)
      {
        scheduler.enqueue(twoRows(filter::kVx, 0.0, filter::kVyaw, 0.0, 1e-2, t, kOdometry));
      }
      scheduler.integrateUpTo(t);
    }
    ASSERT_NEAR(model.status(103.0).gyro_bias_radps[2], 0.01, 0.002);
    ASSERT_TRUE(model.status(103.0).stationary);
    if (only_the_clock)
    {
      scheduler.restampState(50.0, 103.0);  // the clock jumped back 53 s; the estimate is kept
      // The bias stays; the stillness, a judgement over time, must be seen again.
      EXPECT_NEAR(model.status(50.0).gyro_bias_radps[2], 0.01, 0.002);
      EXPECT_FALSE(model.status(50.0).stationary);
      EXPECT_TRUE(scheduler.filter().isInitialized());
      EXPECT_DOUBLE_EQ(scheduler.stateTime(), 50.0);
      // Measurements at the new, earlier times are fused, not rejected as old.
      scheduler.enqueue(twoRows(filter::kVx, 0.0, filter::kVyaw, 0.0, 1e-2, 50.01, kOdometry));
      scheduler.integrateUpTo(50.01);
      EXPECT_EQ(scheduler.sensorCounters()[kOdometry].rejected_out_of_order, 0u);
      EXPECT_EQ(scheduler.sensorCounters()[kOdometry].corrected_late, 0u);
    }
    else
    {
      scheduler.reset();
      EXPECT_EQ(model.status(0.0).gyro_bias_radps[2], 0.0);
      EXPECT_EQ(model.status(0.0).zero_velocity_updates, 0u);
      EXPECT_FALSE(model.status(0.0).stationary);
    }
  }
}

TEST(ChairModelDegrade, SetPoseResetsTheModel)
{
  ChairModel model(allOn());
  filter::FusionScheduler scheduler(filterFor(allOn()), filter::SchedulerOptions());
  scheduler.setAdjuster(&model);
  for (int i = 0; i <= 10; ++i)
  {
    scheduler.enqueue(twoRows(filter::kVx, 0.0, filter::kVyaw, 0.0, 1e-2, 0.1 * i, kOdometry));
    scheduler.integrateUpTo(0.1 * i);
  }
  ASSERT_GT(model.status(1.0).zero_velocity_updates, 0u);
  scheduler.setState(filter::StateVector::Zero(), filter::StateMatrix::Identity() * 1e-4, 2.0);
  EXPECT_EQ(model.status(2.0).zero_velocity_updates, 0u);
}

TEST(ChairModelDegrade, ALateButLivingGyroIsNotTakenForSilent)
{
  ChairModel model(preferGyro());
  const filter::Ekf ekf = initialisedFilter(model.options());
  Measurement gyro = scalarMeasurement(filter::kVyaw, 0.3, 1e-5, 1.5, kImu);
  ASSERT_TRUE(model.adjust(ekf, gyro));
  // A loaded machine delivers the IMU in bursts: at 2.0 s the gyro's samples after 1.5 s are still on
  // their way. Without word of their arrival the gyro looks silent...
  EXPECT_TRUE(wheelYawRateKept(model, ekf, 2.0));
  EXPECT_TRUE(model.status(2.0).imu_silent);
  // ...but a sample of it reached the queue at 1.98 s: it is alive, and its rates will come.
  model.noteArrival(scalarMeasurement(filter::kVyaw, 0.3, 1e-5, 1.6, kImu), 1.98);
  EXPECT_FALSE(wheelYawRateKept(model, ekf, 2.02));
  EXPECT_FALSE(model.status(2.02).imu_silent);
  // An orientation sample's arrival says nothing of the gyro.
  model.noteArrival(scalarMeasurement(filter::kYaw, 0.0, 1e-4, 2.5, kImu), 2.5);
  EXPECT_TRUE(model.status(2.5).imu_silent);
}
