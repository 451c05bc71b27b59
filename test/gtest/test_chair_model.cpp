// The wheelchair models beside the filter: stillness, gyro bias, the compass
// consistency gate, the GPS bias, and the ChairModel that applies them to
// measurements, including a parked chair through the real scheduler.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "scalar_measurement.h"
#include "wheelchair_localization/chair/chair_model.h"
#include "wheelchair_localization/filter/fusion_scheduler.h"

using namespace wheelchair_localization;
using chair::ChairModel;
using chair::ChairModelOptions;
using filter::Measurement;

namespace
{
constexpr int kOdometry = 0;
constexpr int kImu = 1;
constexpr int kGps = 2;

Measurement twoRows(int index_a, double a, int index_b, double b, double variance, double time_s, int sensor)
{
  Measurement m = scalarMeasurement(index_a, a, variance, time_s, sensor);
  chair::setRow(m, index_b, b, variance);
  return m;
}

filter::EkfOptions planarOptions()
{
  filter::EkfOptions options;
  options.process_noise.covariance_per_s = filter::StateMatrix::Identity() * 0.01;
  options.initial_covariance = filter::StateMatrix::Identity() * 1e-6;
  options.two_d_mode = true;
  return options;
}

ChairModelOptions allOn()
{
  ChairModelOptions options;
  options.odometry_sensor_id = kOdometry;
  options.imu_sensor_id = kImu;
  options.gps_sensor_id = kGps;
  options.diff_drive_constraint = options.zero_velocity_updates = options.gyro_bias_estimation = true;
  options.magnetic_disturbance_rejection = options.gps_bias_estimation = true;
  return options;
}
}  // namespace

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

TEST(GyroBiasEstimator, StillReadingsConvergeOnTheBiasAndUncertaintyGrowsWhileMoving)
{
  chair::GyroBiasEstimator estimator(0.01, 2e-5);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.0035);
  for (int i = 0; i < 500; ++i)
  {
    estimator.predict(i * 0.01);
    estimator.observeStill(2, 0.002 + noise(rng), 0.0035 * 0.0035);
  }
  EXPECT_NEAR(estimator.bias(2), 0.002, 0.0005);
  const double settled = estimator.variance(2);
  EXPECT_LT(settled, 1e-7);
  estimator.predict(4.99 + 100.0);  // 100 s of driving after the last still reading, nothing observed
  EXPECT_NEAR(estimator.variance(2), settled + 4e-10 * 100.0, 1e-12);
  EXPECT_EQ(estimator.bias(0), 0.0);  // axes are independent
}

TEST(YawConsistencyGate, AcceptsAYawThatFollowsTheGyroAndStopsADriftingOne)
{
  chair::YawConsistencyGate gate(2.0, 10.83, 1.2e-7, 2.0);
  const double variance = std::pow(0.2 * M_PI / 180.0, 2);
  double yaw = 0.0;
  // Turning at 0.3 rad/s, compass and gyro agree.
  for (int i = 0; i <= 300; ++i)
  {
    const double t = i * 0.01;
    gate.addRate(t, 0.3);
    yaw = 0.3 * t;
    EXPECT_TRUE(gate.accept(t, yaw, variance, variance, yaw, 1e-4)) << t;
  }
  // Standing still by a steel door: the compass swings 10 degrees in a second, the gyro says nothing.
  bool stopped = false;
  for (int i = 1; i <= 100; ++i)
  {
    const double t = 3.0 + i * 0.01;
    gate.addRate(t, 0.0);
    stopped |= !gate.accept(t, yaw + (10.0 * M_PI / 180.0) * i / 100.0, variance, variance, yaw, 1e-4);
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
    back = gate.accept(t, yaw, variance, variance, yaw, 1e-4);
  }
  EXPECT_TRUE(back);
  EXPECT_FALSE(gate.disturbed());
}

TEST(GpsBiasModel, AConstantOffsetBecomesBiasNotMotionAndJumpsAreGated)
{
  chair::GpsBiasModel model(300.0, 2.0, 4.0);
  double value = 0.0, variance = 0.0;
  // The chair is well known to be at x = 0 (odometry); the receiver says 3 m, every second.
  for (int i = 0; i < 120; ++i)
  {
    model.predict(i);
    ASSERT_TRUE(model.prepare(0, 3.0, 13.0, 0.0, 0.01, value, variance));
    model.learn(0);
  }
  EXPECT_NEAR(model.bias(0), 3.0, 0.3);
  EXPECT_NEAR(value, 0.0, 0.3);  // what reaches the filter: the fix minus the bias
  EXPECT_GT(variance, 9.0 * 0.99);  // the white part of 13 m^2 beside the 4 m^2 bias share
  // A multipath jump of 40 m is refused and counted.
  model.predict(120.0);
  EXPECT_FALSE(model.prepare(0, 43.0, 13.0, 0.0, 0.01, value, variance));
  EXPECT_EQ(model.rejected(), 1u);
  // Unobserved for a long time, the bias decays towards zero and its variance back to the prior.
  model.predict(120.0 + 3000.0);
  EXPECT_NEAR(model.bias(0), 0.0, 1e-3);
  EXPECT_NEAR(model.variance(0), 4.0, 1e-3);
}

TEST(ChairModel, OdometryGetsTheNonHolonomicRowsAndZeroVelocityWhenStill)
{
  ChairModel model(allOn());
  filter::Ekf ekf(planarOptions());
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
  EXPECT_TRUE(model.status().stationary);
  EXPECT_EQ(still.covariance(chair::findRow(still, filter::kVyaw), chair::findRow(still, filter::kVyaw)), 1e-6);
  EXPECT_EQ(model.status().zero_velocity_updates, 2u);  // at 1.5 s and 1.6 s, a window after 1.0 s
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

TEST(ChairModel, AParkedChairWithABiasedGyroKeepsItsHeading)
{
  // Only angular velocity from the IMU (as when the compass is rejected), biased by 0.01 rad/s,
  // and the wheels standing still: without the model the heading drifts, with it it stays.
  for (bool with_model : { false, true })
  {
    filter::FusionScheduler scheduler(planarOptions(), filter::SchedulerOptions());
    ChairModelOptions options = allOn();
    options.magnetic_disturbance_rejection = options.gps_bias_estimation = false;
    ChairModel model(options);
    if (with_model)
    {
      scheduler.setAdjuster(&model);
    }
    scheduler.enqueue(scalarMeasurement(filter::kYaw, 0.0, 1e-6, 0.0, kImu));
    for (int i = 1; i <= 6000; ++i)  // 60 s at 100 Hz
    {
      const double t = i * 0.01;
      scheduler.enqueue(scalarMeasurement(filter::kVyaw, 0.01, 0.0035 * 0.0035, t, kImu));
      if (i % 2 == 0)
      {
        scheduler.enqueue(twoRows(filter::kVx, 0.0, filter::kVyaw, 0.0, 1e-2, t, kOdometry));
      }
      scheduler.integrateUpTo(t);
    }
    const double yaw = scheduler.filter().state()(filter::kYaw);
    if (with_model)
    {
      EXPECT_LT(std::abs(yaw), 0.01) << "heading drifted with the chair model";
      EXPECT_NEAR(model.status().gyro_bias_radps[2], 0.01, 0.001);
    }
    else
    {
      EXPECT_GT(std::abs(yaw), 0.1) << "the baseline should drift with a biased gyro";
    }
  }
}

TEST(ChairModel, TheGyroYawRateReplacesTheWheelsButStillnessIsStillSeen)
{
  ChairModelOptions options = allOn();
  options.prefer_gyro_yaw_rate = true;
  ChairModel model(options);
  filter::Ekf ekf(planarOptions());
  ekf.correct(scalarMeasurement(filter::kX, 0.0, 1.0));
  // Turning on the spot: no forward speed, but a yaw rate: not still, and the wheels' yaw rate is dropped.
  for (int i = 0; i <= 10; ++i)
  {
    Measurement turning = twoRows(filter::kVx, 0.0, filter::kVyaw, 0.5, 1e-3, 0.1 * i, kOdometry);
    ASSERT_TRUE(model.adjust(ekf, turning));
    EXPECT_LT(chair::findRow(turning, filter::kVyaw), 0);
    EXPECT_GE(chair::findRow(turning, filter::kVx), 0);
  }
  EXPECT_FALSE(model.status().stationary);
}

TEST(ChairModel, ALateFixIsMovedAlongByTheFiltersVelocity)
{
  ChairModelOptions options = allOn();
  ChairModel model(options);
  filter::FusionScheduler scheduler(planarOptions(), filter::SchedulerOptions());
  // The chair heads north (yaw 90 deg) at 1.5 m/s.
  filter::StateVector state = filter::StateVector::Zero();
  state(filter::kYaw) = M_PI / 2;
  state(filter::kVx) = 1.5;
  scheduler.setState(state, filter::StateMatrix::Identity() * 1e-4, 10.0);
  Measurement fix = twoRows(filter::kX, 0.0, filter::kY, 0.0, 4.0, 9.8, kGps);
  ASSERT_TRUE(model.bringForward(scheduler.filter(), fix, 10.0));
  EXPECT_NEAR(fix.values(0), 0.0, 1e-9);
  EXPECT_NEAR(fix.values(1), 0.3, 1e-9);  // 0.2 s late, 1.5 m/s north
  Measurement other = scalarMeasurement(filter::kVx, 1.0, 1e-3, 9.8, kOdometry);
  EXPECT_FALSE(model.bringForward(scheduler.filter(), other, 10.0));  // only GPS fixes are restated

  // Through the scheduler: with a limit, the late fix is fused; without one, it is rejected as late.
  for (double limit : { 0.0, 0.5 })
  {
    filter::SchedulerOptions scheduler_options;
    scheduler_options.late_measurement_limit_s = limit;
    filter::FusionScheduler late(planarOptions(), scheduler_options);
    ChairModel fresh(options);
    late.setAdjuster(&fresh);
    late.setState(state, filter::StateMatrix::Identity() * 1e-4, 10.0);
    late.enqueue(twoRows(filter::kX, 0.0, filter::kY, 0.0, 4.0, 9.8, kGps));
    late.integrateUpTo(10.0);
    const filter::SensorCounters& counters = late.sensorCounters()[kGps];
    EXPECT_EQ(counters.fused, limit > 0.0 ? 1u : 0u);
    EXPECT_EQ(counters.rejected_late, limit > 0.0 ? 0u : 1u);
  }
}
