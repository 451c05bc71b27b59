// The compass' constant offset as a filter state (compass_offset_std): a mounting, a declination or an
// AHRS lag that no amount of driving averages away, which only an absolute course (GPS) can teach.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "chair_test_support.h"
#include "wheelchair_localization/filter/angles.h"
#include "wheelchair_localization/filter/fusion_scheduler.h"

using namespace wheelchair_localization;
using namespace wheelchair_localization::chair_test;
using chair::ChairModel;
using chair::ChairModelOptions;

namespace
{

constexpr double kTrueOffsetRad = 0.03;  // the compass reads the heading plus this (1.7 sigma)
constexpr double kOffsetStdRad = 0.0175;

struct Drive
{
  double heading_error_rad;
  double heading_std_rad;
  double offset_rad;
  double offset_std_rad;
};

// What tells the filter the chair's true course, once a second.
enum class Course
{
  kNone,
  kFixes,                 // a fix along the true track
  kDopplerSpeed,          // the receiver's velocity, its speed fused only
  kDopplerSpeedAndCourse  // the same with doppler_course (its component across the heading)
};

// Ten minutes east at 1.5 m/s: wheels at 50 Hz, gyro at 100 Hz, a compass at 10 Hz that reads the heading
// plus kTrueOffsetRad (and 0.5 deg of noise), and the course's source.
Drive driveEast(double offset_std_rad, Course course)
{
  const bool with_fixes = course == Course::kFixes;
  const bool with_doppler = course == Course::kDopplerSpeed || course == Course::kDopplerSpeedAndCourse;
  ChairModelOptions options = allOn();
  options.compass.magnetic_disturbance_rejection = false;
  options.compass.compass_offset_std_rad = offset_std_rad;
  options.compass.compass_correlation_length_m = 2.0;  // as configured: 3 deg from place to place
  options.gps.gps_bias_estimation = with_fixes;
  options.odometry_scale.odometry_scale_estimation = with_doppler;
  options.odometry_scale.doppler_course = course == Course::kDopplerSpeedAndCourse;
  options.gps_velocity_sensor_id = with_doppler ? kGpsVelocity : -1;
  filter::EkfOptions filter_options = filterFor(options);
  filter_options.initial_covariance(filter::kVx, filter::kVx) = 4.0;
  filter_options.process_noise.covariance_per_s(filter::kYaw, filter::kYaw) = 1e-8;  // the gyro carries it
  filter::FusionScheduler scheduler(filter_options, filter::SchedulerOptions());
  ChairModel model(options);
  scheduler.setAdjuster(&model);
  std::mt19937 random(7);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double compass_std = 0.0087;
  scheduler.enqueue(scalarMeasurement(filter::kYaw, kTrueOffsetRad, compass_std * compass_std, 0.0, kImu));
  for (int i = 1; i <= 100 * 600; ++i)
  {
    const double t = i * 0.01;
    scheduler.enqueue(scalarMeasurement(filter::kVyaw, 0.0035 * unit(random), 0.0035 * 0.0035, t, kImu));
    if (i % 2 == 0)
    {
      scheduler.enqueue(twoRows(filter::kVx, 1.5, filter::kVyaw, 0.0, 1e-4, t, kOdometry));
    }
    if (i % 10 == 0)
    {
      scheduler.enqueue(scalarMeasurement(filter::kYaw, kTrueOffsetRad + compass_std * unit(random),
                                          compass_std * compass_std, t, kImu));
    }
    if (with_fixes && i % 100 == 0)
    {
      scheduler.enqueue(
          twoRows(filter::kX, 1.5 * t + 0.5 * unit(random), filter::kY, 0.5 * unit(random), 1.0, t, kGps));
    }
    if (with_doppler && i % 100 == 0)  // 0.1 m/s of noise per axis, as reported
    {
      scheduler.enqueue(
          twoRows(filter::kVx, 1.5 + 0.1 * unit(random), filter::kVy, 0.1 * unit(random), 0.01, t, kGpsVelocity));
    }
    scheduler.integrateUpTo(t);
  }
  const filter::Ekf& ekf = scheduler.filter();
  const int offset = filter::kStateSize + filter::kCompassOffset;
  return { filter::wrapAngle(ekf.state()(filter::kYaw)), std::sqrt(ekf.covariance()(filter::kYaw, filter::kYaw)),
           ekf.biasState()(filter::kCompassOffset), std::sqrt(ekf.augmentedCovariance()(offset, offset)) };
}

}  // namespace

TEST(ChairCompassOffset, TheOptionMakesTheOffsetAConstantState)
{
  ChairModelOptions options = allOn();
  EXPECT_FALSE(chair::biasStateOptions(options).models[filter::kCompassOffset].enabled);
  options.compass.compass_offset_std_rad = kOffsetStdRad;
  const filter::BiasStateModel model = chair::biasStateOptions(options).models[filter::kCompassOffset];
  EXPECT_TRUE(model.enabled);
  EXPECT_DOUBLE_EQ(model.initial_std, kOffsetStdRad);
  EXPECT_EQ(model.random_walk, 0.0);
  EXPECT_EQ(model.time_constant_s, 0.0);
}

TEST(ChairCompassOffset, WithoutAnAbsoluteCourseTheHeadingIsNeverSurerThanTheOffset)
{
  // The compass alone cannot tell its offset from the heading: after 900 m the filter still says the
  // heading is as uncertain as the offset, and the 0.03 rad it is wrong by lies within that.
  const Drive with_offset = driveEast(kOffsetStdRad, Course::kNone);
  EXPECT_GT(with_offset.heading_std_rad, 0.9 * kOffsetStdRad);
  EXPECT_LT(std::abs(with_offset.heading_error_rad - kTrueOffsetRad), 2e-3);  // it follows the compass
  EXPECT_LT(std::abs(with_offset.heading_error_rad), 3.0 * with_offset.heading_std_rad);
  EXPECT_GT(with_offset.offset_std_rad, 0.9 * kOffsetStdRad);
  // Without the state the same compass makes the heading far surer than it is right.
  const Drive without = driveEast(0.0, Course::kNone);
  EXPECT_LT(without.heading_std_rad, 0.4 * kOffsetStdRad);
  EXPECT_GT(std::abs(without.heading_error_rad), 4.0 * without.heading_std_rad);
}

TEST(ChairCompassOffset, AGpsTrackTeachesTheOffset)
{
  // Fixes along the true track: driving 'east' at the compass' heading would leave it by 0.03 rad times
  // the distance, so the filter learns the offset and the heading from the course.
  const Drive drive = driveEast(kOffsetStdRad, Course::kFixes);
  EXPECT_NEAR(drive.offset_rad, kTrueOffsetRad, 3.0 * drive.offset_std_rad);
  EXPECT_LT(drive.offset_std_rad, 0.3 * kOffsetStdRad);
  EXPECT_LT(std::abs(drive.heading_error_rad), 3.0 * drive.heading_std_rad);
  EXPECT_LT(std::abs(drive.heading_error_rad), 0.005);
}

TEST(ChairCompassOffset, TheDopplerVelocityAcrossTheHeadingTeachesTheOffset)
{
  // No fixes: the receiver's velocity alone. Its speed says nothing of the heading; with doppler_course
  // its component across the heading does (a chair does not slip sideways): 0.1 m/s of noise at 1.5 m/s
  // is 0.067 rad per epoch, some 0.003 rad over the ten minutes' epochs.
  const Drive speed_only = driveEast(kOffsetStdRad, Course::kDopplerSpeed);
  EXPECT_GT(speed_only.offset_std_rad, 0.9 * kOffsetStdRad);
  EXPECT_LT(std::abs(speed_only.heading_error_rad - kTrueOffsetRad), 2e-3);
  const Drive course = driveEast(kOffsetStdRad, Course::kDopplerSpeedAndCourse);
  EXPECT_NEAR(course.offset_rad, kTrueOffsetRad, 3.0 * course.offset_std_rad);
  EXPECT_LT(course.offset_std_rad, 0.3 * kOffsetStdRad);
  EXPECT_LT(std::abs(course.heading_error_rad), 3.0 * course.heading_std_rad);
  EXPECT_LT(std::abs(course.heading_error_rad), 0.01);
}
