#include <gtest/gtest.h>

#include "wheelchair_localization/conversion/measurement_conversion.h"

using namespace wheelchair_localization;
using namespace wheelchair_localization::conversion;

TEST(MeasurementConversion, PoseVectorRoundTripsRpy)
{
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = quaternionFromRpy(0.1, -0.2, 2.5).toRotationMatrix();
  pose.translation() << 1.0, 2.0, 3.0;
  const Vector6d v = poseVector(pose);
  EXPECT_NEAR(v(0), 1.0, 1e-12);
  EXPECT_NEAR(v(3), 0.1, 1e-12);
  EXPECT_NEAR(v(4), -0.2, 1e-12);
  EXPECT_NEAR(v(5), 2.5, 1e-12);
}

TEST(MeasurementConversion, TwistOfOffsetRotatedSensor)
{
  // Sensor 1 m ahead of base_link, turned 90 degrees left.
  Eigen::Isometry3d base_from_sensor = Eigen::Isometry3d::Identity();
  base_from_sensor.linear() = quaternionFromRpy(0, 0, M_PI / 2).toRotationMatrix();
  base_from_sensor.translation() << 1.0, 0.0, 0.0;
  // Base turning on the spot at 0.5 rad/s: the sensor moves at 0.5 m/s along base +y,
  // which is the sensor's own +x.
  Vector6d twist_sensor;
  twist_sensor << 0.5, 0.0, 0.0, 0.0, 0.0, 0.5;
  Matrix6d covariance = Matrix6d::Identity();
  covariance(0, 0) = 4.0;
  Vector6d twist_base;
  Matrix6d covariance_base;
  twistInBaseFrame(base_from_sensor, twist_sensor, covariance, twist_base, covariance_base);
  EXPECT_NEAR(twist_base(0), 0.0, 1e-12);
  EXPECT_NEAR(twist_base(1), 0.0, 1e-12);
  EXPECT_NEAR(twist_base(5), 0.5, 1e-12);
  // The sensor's x variance is the base's y variance.
  EXPECT_NEAR(covariance_base(1, 1), 4.0, 1e-12);
  EXPECT_NEAR(covariance_base(0, 0), 1.0, 1e-12);
}

TEST(MeasurementConversion, GravityRemovedForLevelAndTiltedSensor)
{
  const Eigen::Vector3d level = removeGravity(Eigen::Vector3d(0.1, 0.0, 9.8), Eigen::Quaterniond::Identity(), 9.8);
  EXPECT_NEAR(level.x(), 0.1, 1e-12);
  EXPECT_NEAR(level.z(), 0.0, 1e-12);
  // Pitched nose-down by 30 degrees at rest: gravity shows up on +x.
  const Eigen::Quaterniond pitched = quaternionFromRpy(0.0, M_PI / 6.0, 0.0);
  const Eigen::Vector3d at_rest(-9.8 * std::sin(M_PI / 6.0), 0.0, 9.8 * std::cos(M_PI / 6.0));
  EXPECT_LT(removeGravity(at_rest, pitched, 9.8).norm(), 1e-12);
}

TEST(MeasurementConversion, DifferentialPoseBecomesBodyTwist)
{
  PoseSensorState state;
  Eigen::Isometry3d first = Eigen::Isometry3d::Identity();
  first.linear() = quaternionFromRpy(0, 0, M_PI / 2).toRotationMatrix();
  Eigen::Isometry3d second = first;
  second.translation() << 0.0, 1.0, 0.0;  // 1 m forward along the body's x (world y)
  Vector6d twist;
  Matrix6d covariance;
  EXPECT_FALSE(state.differentiate(1.0, first, Matrix6d::Identity() * 0.01, twist, covariance));
  ASSERT_TRUE(state.differentiate(1.5, second, Matrix6d::Identity() * 0.01, twist, covariance));
  EXPECT_NEAR(twist(0), 2.0, 1e-12);
  EXPECT_NEAR(twist(1), 0.0, 1e-12);
  EXPECT_NEAR(covariance(0, 0), 0.02 / 0.25, 1e-12);
}

TEST(MeasurementConversion, RelativePoseStartsAtZero)
{
  PoseSensorState state;
  Eigen::Isometry3d first = Eigen::Isometry3d::Identity();
  first.translation() << 10.0, 5.0, 0.0;
  Eigen::Isometry3d later = first;
  later.translation().x() += 2.0;
  EXPECT_LT(poseVector(state.makeRelative(first)).norm(), 1e-12);
  EXPECT_NEAR(poseVector(state.makeRelative(later))(0), 2.0, 1e-12);
}

TEST(MeasurementConversion, BlockMeasurementHonoursUpdateVector)
{
  filter::UpdateVector mask{};
  mask[filter::kVx] = mask[filter::kVyaw] = mask[filter::kX] = true;
  Vector6d twist;
  twist << 1, 2, 3, 4, 5, 6;
  const filter::Measurement m = filter::selectMeasurement(2.0, 1, filter::kVx, twist, Matrix6d::Identity(), mask, 3.0);
  ASSERT_EQ(m.size(), 2);  // kX belongs to the pose block, not this one
  EXPECT_EQ(m.state_indices[0], filter::kVx);
  EXPECT_EQ(m.state_indices[1], filter::kVyaw);
  EXPECT_DOUBLE_EQ(m.values(1), 6.0);
}
