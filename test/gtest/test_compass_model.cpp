// The compass' yaw as it is fused: the floor, the AHRS's correlation time, the place-to-place deviation
// over the distance driven, and a repeated stamp.
#include <cmath>

#include <gtest/gtest.h>

#include "chair_test_support.h"
#include "wheelchair_localization/chair/compass_model.h"

using namespace wheelchair_localization;
using namespace wheelchair_localization::chair_test;
using chair::CompassModel;
using chair::CompassOptions;
using filter::Measurement;

namespace
{

CompassOptions compassOptions(double std_floor_rad, double correlation_time_s, double correlation_length_m = 0.0)
{
  CompassOptions options;
  options.compass_std_floor_rad = std_floor_rad;
  options.compass_correlation_time_s = correlation_time_s;
  options.compass_correlation_length_m = correlation_length_m;
  return options;
}

// A planar filter already started, moving east at speed_mps.
filter::Ekf movingFilter(double speed_mps)
{
  filter::Ekf ekf(planarOptions());
  ekf.correct(scalarMeasurement(filter::kX, 0.0, 1.0));
  filter::StateVector state = ekf.state();
  state(filter::kVx) = speed_mps;
  ekf.setState(state, ekf.covariance());
  return ekf;
}

// The variance the model gives a yaw sample of device variance `variance` at time_s.
double fusedVariance(CompassModel& model, const filter::Ekf& ekf, double variance, double time_s)
{
  Measurement compass = scalarMeasurement(filter::kYaw, 0.3, variance, time_s, kImu);
  EXPECT_TRUE(model.adjust(ekf, compass, 0, 0.0));
  EXPECT_DOUBLE_EQ(0.3, compass.values(0));  // the yaw itself is kept
  return compass.covariance(0, 0);
}

}  // namespace

TEST(CompassModel, TheCompassIsFusedWithAtLeastItsFloorButKeepsALargerVariance)
{
  CompassModel model(compassOptions(0.15, 0.0));
  const filter::Ekf ekf = movingFilter(0.0);
  // The device's clean-field accuracy (0.5 degrees) is raised to the floor.
  EXPECT_DOUBLE_EQ(0.15 * 0.15, fusedVariance(model, ekf, std::pow(0.0087, 2), 0.0));
  // A device that already reports worse than the floor keeps its own variance.
  EXPECT_DOUBLE_EQ(0.04, fusedVariance(model, ekf, 0.04, 1.0));
}

TEST(CompassModel, ASampleRepeatingTheLastStampAddsNothingToACorrelatedHeading)
{
  CompassModel model(compassOptions(0.0, 5.0));
  const filter::Ekf ekf = movingFilter(0.0);
  const double variance = 0.01;
  Measurement first = twoRows(filter::kYaw, 0.3, filter::kVyaw, 0.0, variance, 1.0, kImu);
  const int first_row = chair::findRow(first, filter::kYaw);
  ASSERT_TRUE(model.adjust(ekf, first, first_row, 0.0));
  EXPECT_DOUBLE_EQ(variance, first.covariance(first_row, first_row));
  // A burst stamped on arrival: the same stamp again. The yaw row goes, the gyro's rate stays.
  Measurement repeat = twoRows(filter::kYaw, 0.3, filter::kVyaw, 0.0, variance, 1.0, kImu);
  ASSERT_TRUE(model.adjust(ekf, repeat, chair::findRow(repeat, filter::kYaw), 0.0));
  EXPECT_LT(chair::findRow(repeat, filter::kYaw), 0);
  EXPECT_GE(chair::findRow(repeat, filter::kVyaw), 0);
  EXPECT_EQ(1u, model.repeatsSkipped());
  // The next stamp, 20 ms on, is inflated by the correlation time over its interval, as always.
  EXPECT_NEAR(variance * 5.0 / 0.02, fusedVariance(model, ekf, variance, 1.02), 1e-9);
}

TEST(CompassModel, ThePlaceToPlaceDeviationIsLearntPerCorrelationLengthDriven)
{
  // 2 m correlation length, 3 deg deviation: a chair driving 1 m/s with compass samples 0.1 s apart moves
  // a twentieth of a length per sample, so each carries twenty deviations' variance (the heading learns one
  // deviation's worth per length); a parked chair's samples carry next to nothing; the first carries one.
  const double length_m = 2.0, device_variance = 1e-4;
  CompassOptions options = compassOptions(0.0, 0.0, length_m);
  const double deviation = options.compass_local_deviation_std_rad * options.compass_local_deviation_std_rad;
  CompassModel driving(options);
  const filter::Ekf moving = movingFilter(1.0);
  EXPECT_NEAR(device_variance + deviation, fusedVariance(driving, moving, device_variance, 0.0), 1e-12);
  EXPECT_NEAR(device_variance + 20.0 * deviation, fusedVariance(driving, moving, device_variance, 0.1), 1e-9);
  CompassModel parked(options);
  const filter::Ekf still = movingFilter(0.0);
  fusedVariance(parked, still, device_variance, 0.0);
  EXPECT_GT(fusedVariance(parked, still, device_variance, 0.1), 1e3 * deviation);
  // A first sample that initialises the filter starts the heading as uncertain as a first fused one.
  Measurement first = scalarMeasurement(filter::kYaw, 0.3, device_variance, 0.0, kImu);
  CompassModel(options).initializing(first, 0);
  EXPECT_NEAR(device_variance + deviation, first.covariance(0, 0), 1e-12);
  // The floor, where larger than the deviation, stands in for it.
  options.compass_std_floor_rad = 0.1;
  CompassModel floored(options);
  EXPECT_NEAR(device_variance + 0.01, fusedVariance(floored, moving, device_variance, 0.0), 1e-12);
}

TEST(CompassModel, AResetForgetsTheLastSample)
{
  CompassModel model(compassOptions(0.0, 5.0));
  const filter::Ekf ekf = movingFilter(0.0);
  fusedVariance(model, ekf, 0.01, 1.0);
  Measurement repeat = scalarMeasurement(filter::kYaw, 0.3, 0.01, 1.0, kImu);
  EXPECT_FALSE(model.adjust(ekf, repeat, 0, 0.0));  // only the yaw row, skipped: nothing left
  model.reset();
  EXPECT_EQ(0u, model.repeatsSkipped());
  EXPECT_DOUBLE_EQ(0.01, fusedVariance(model, ekf, 0.01, 1.0));  // a first sample again
}
