// The wheels' twist as it is fused: no sideways motion, zero-velocity updates, the gyro's yaw rate
// preferred while there is a gyro.
#include <limits>

#include <gtest/gtest.h>

#include "chair_test_support.h"
#include "wheelchair_localization/chair/wheel_odometry_model.h"

using namespace wheelchair_localization;
using namespace wheelchair_localization::chair_test;
using chair::WheelOdometryModel;
using chair::WheelOdometryOptions;
using filter::Measurement;

namespace
{
constexpr double kNoGate = std::numeric_limits<double>::infinity();

WheelOdometryOptions allOptions()
{
  WheelOdometryOptions options;
  options.diff_drive_constraint = options.prefer_gyro_yaw_rate = options.zero_velocity_updates = true;
  return options;
}

Measurement twist(double speed_mps, double yaw_rate_radps, double time_s)
{
  return twoRows(filter::kVx, speed_mps, filter::kVyaw, yaw_rate_radps, 1e-3, time_s, kOdometry);
}
}  // namespace

TEST(WheelOdometryModel, ADrivingChairGetsNoSidewaysMotionAndTheGyrosYawRate)
{
  WheelOdometryModel model(allOptions());
  Measurement moving = twist(1.0, 0.2, 0.0);
  EXPECT_FALSE(model.adjust(moving, true, kNoGate));
  EXPECT_LT(chair::findRow(moving, filter::kVyaw), 0);  // the gyro's is fused instead
  for (int index : { filter::kVy, filter::kVz })
  {
    const int row = chair::findRow(moving, index);
    ASSERT_GE(row, 0);
    EXPECT_EQ(0.0, moving.values(row));
    EXPECT_EQ(1e-4, moving.covariance(row, row));
  }
  EXPECT_EQ(1.0, moving.values(chair::findRow(moving, filter::kVx)));
  // No gyro heard: the wheels' yaw rate is the only one there is, and it is counted.
  Measurement without_gyro = twist(1.0, 0.2, 0.02);
  model.adjust(without_gyro, false, kNoGate);
  EXPECT_GE(chair::findRow(without_gyro, filter::kVyaw), 0);
  EXPECT_EQ(1u, model.wheelYawRatesForSilentGyro());
  // A measured sideways speed is the user's, not replaced.
  Measurement measured = twoRows(filter::kVx, 1.0, filter::kVy, 0.05, 1e-3, 0.04, kOdometry);
  model.adjust(measured, true, kNoGate);
  EXPECT_EQ(0.05, measured.values(chair::findRow(measured, filter::kVy)));
}

TEST(WheelOdometryModel, AParkedChairIsPinnedStillThroughTheGate)
{
  WheelOdometryModel model(allOptions());
  Measurement still;
  bool pinned = false;
  for (int i = 0; i <= 6; ++i)
  {
    still = twist(0.0, 0.0, 1.0 + 0.1 * i);
    pinned = model.adjust(still, true, 5.0);
  }
  EXPECT_TRUE(pinned);
  EXPECT_TRUE(model.stationary());
  EXPECT_EQ(2u, model.zeroVelocityUpdates());  // at 1.5 s and 1.6 s, a window after 1.0 s
  for (int index : { filter::kVx, filter::kVy, filter::kVz, filter::kVyaw })
  {
    const int row = chair::findRow(still, index);
    ASSERT_GE(row, 0);
    EXPECT_EQ(0.0, still.values(row));
    EXPECT_EQ(1e-6, still.covariance(row, row));
  }
  EXPECT_EQ(5.0, still.mahalanobis_threshold);
  // A gap in the wheels' messages: stillness must be seen for a whole window again; a reset forgets all.
  model.restartClock();
  EXPECT_FALSE(model.stationary());
  model.reset();
  EXPECT_EQ(0u, model.zeroVelocityUpdates());
}
