// A sensor's readings into measurements of base_link without ROS: an IMU on a rotated mount (REP-145),
// gravity with and without the message's orientation, absent quantities, an offset twist sensor, relative
// and differential poses.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "wheelchair_localization/conversion/sensor_readings.h"

using namespace wheelchair_localization;
using namespace wheelchair_localization::conversion;

namespace
{

// The measurements a conversion sinks, and the value of state element `index` in them (NaN when absent).
struct Collected
{
  std::vector<filter::Measurement> measurements;
  MeasurementSink sink()
  {
    return [this](const filter::Measurement& m) { measurements.push_back(m); };
  }
  double value(int index) const
  {
    for (const filter::Measurement& m : measurements)
    {
      for (int row = 0; row < m.size(); ++row)
      {
        if (m.state_indices[row] == index)
        {
          return m.values(row);
        }
      }
    }
    return std::nan("");
  }
};

SensorConversionOptions fusing(std::initializer_list<int> indices)
{
  SensorConversionOptions options;
  for (int index : indices)
  {
    options.update_vector[index] = true;
  }
  return options;
}

// An IMU mounted upside down and turned 90 degrees left on the chair.
Eigen::Isometry3d upsideDownMount()
{
  Eigen::Isometry3d base_from_imu = Eigen::Isometry3d::Identity();
  base_from_imu.linear() = quaternionFromRpy(M_PI, 0.0, M_PI / 2).toRotationMatrix();
  return base_from_imu;
}

ImuReading levelReadingOf(const Eigen::Quaterniond& world_from_base, const Eigen::Isometry3d& base_from_imu)
{
  ImuReading reading;
  reading.orientation_present = reading.orientation_valid = true;
  reading.world_from_imu = world_from_base * Eigen::Quaterniond(base_from_imu.rotation());
  reading.orientation_covariance = Eigen::Matrix3d::Identity() * 1e-4;
  const Eigen::Matrix3d imu_from_base = base_from_imu.rotation().transpose();
  reading.angular_velocity_present = true;
  reading.angular_velocity_radps = imu_from_base * Eigen::Vector3d(0.0, 0.0, 0.2);  // the chair turns left
  reading.angular_velocity_covariance = Eigen::Matrix3d::Identity() * 1e-6;
  reading.linear_acceleration_present = true;
  // At rest the accelerometer reads the specific force, 1 g up in the world.
  reading.linear_acceleration_mps2 = reading.world_from_imu.conjugate() * Eigen::Vector3d(0.0, 0.0, 9.80665);
  reading.linear_acceleration_covariance = Eigen::Matrix3d::Identity() * 1e-2;
  return reading;
}

}  // namespace

TEST(SensorReadings, AnImuOnARotatedMountMeasuresTheChairsOrientationAndRates)
{
  const Eigen::Isometry3d mount = upsideDownMount();
  const Eigen::Quaterniond world_from_base = quaternionFromRpy(0.0, 0.0, 0.3);
  const SensorConversionOptions options =
      fusing({ filter::kRoll, filter::kPitch, filter::kYaw, filter::kVyaw, filter::kAx, filter::kAz });
  Collected out;
  imuMeasurements(1.0, levelReadingOf(world_from_base, mount), mount, Eigen::Quaterniond::Identity(), options,
                  out.sink());
  ASSERT_EQ(out.measurements.size(), 3u);  // orientation, rates, acceleration
  EXPECT_NEAR(out.value(filter::kYaw), 0.3, 1e-9);
  EXPECT_NEAR(out.value(filter::kRoll), 0.0, 1e-9);
  EXPECT_NEAR(out.value(filter::kPitch), 0.0, 1e-9);
  EXPECT_NEAR(out.value(filter::kVyaw), 0.2, 1e-12);
  // Gravity left in (robot_localization's default): +1 g up in base_link, whatever the mount.
  EXPECT_NEAR(out.value(filter::kAz), 9.80665, 1e-9);
  EXPECT_NEAR(out.value(filter::kAx), 0.0, 1e-9);
  EXPECT_EQ(out.measurements[0].sensor_id, options.sensor_id);
}

TEST(SensorReadings, GravityIsRemovedWithTheMessagesOrientationOrElseTheFilters)
{
  const Eigen::Isometry3d mount = upsideDownMount();
  const Eigen::Quaterniond world_from_base = quaternionFromRpy(0.05, -0.03, 1.0);
  SensorConversionOptions options = fusing({ filter::kAx, filter::kAy, filter::kAz });
  options.remove_gravitational_acceleration = true;
  for (const bool with_orientation : { true, false })
  {
    ImuReading reading = levelReadingOf(world_from_base, mount);
    reading.orientation_present = with_orientation;
    Collected out;
    imuMeasurements(1.0, reading, mount, world_from_base, options, out.sink());
    ASSERT_EQ(out.measurements.size(), 1u);
    for (int index : { filter::kAx, filter::kAy, filter::kAz })
    {
      EXPECT_NEAR(out.value(index), 0.0, 1e-9) << with_orientation;
    }
  }
}

TEST(SensorReadings, AbsentQuantitiesGiveNothingAndAnImpossibleOrientationIsRejectedNotFused)
{
  const Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  ImuReading reading = levelReadingOf(Eigen::Quaterniond::Identity(), mount);
  reading.angular_velocity_present = false;
  reading.orientation_valid = false;  // a zero quaternion in the message
  Collected out;
  imuMeasurements(1.0, reading, mount, Eigen::Quaterniond::Identity(), fusing({ filter::kYaw, filter::kVyaw }),
                  out.sink());
  ASSERT_EQ(out.measurements.size(), 1u);
  EXPECT_TRUE(std::isnan(out.value(filter::kYaw)));  // the filter counts it as invalid
}

TEST(SensorReadings, AnOffsetTwistSensorOnATurningChairSeesOnlyTheTurn)
{
  // A sensor 0.5 m ahead of base_link; the chair turns on the spot at 1 rad/s: the sensor moves sideways.
  Eigen::Isometry3d base_from_sensor = Eigen::Isometry3d::Identity();
  base_from_sensor.translation() << 0.5, 0.0, 0.0;
  TwistReading reading;
  reading.twist << 0.0, 0.5, 0.0, 0.0, 0.0, 1.0;
  reading.covariance = Matrix6d::Identity() * 1e-4;
  Collected out;
  twistMeasurements(2.0, reading, base_from_sensor, fusing({ filter::kVx, filter::kVy, filter::kVyaw }), out.sink());
  EXPECT_NEAR(out.value(filter::kVx), 0.0, 1e-12);
  EXPECT_NEAR(out.value(filter::kVy), 0.0, 1e-12);
  EXPECT_NEAR(out.value(filter::kVyaw), 1.0, 1e-12);
}

TEST(SensorReadings, RelativeAndDifferentialPoses)
{
  PoseReading first, second;
  first.pose.translation() << 10.0, 5.0, 0.0;
  second.pose.translation() << 11.0, 5.0, 0.0;
  first.covariance = second.covariance = Matrix6d::Identity() * 0.01;
  SensorConversionOptions options = fusing({ filter::kX, filter::kY });
  options.relative = true;
  PoseSensorState relative_state;
  Collected relative;
  poseMeasurements(1.0, first, Eigen::Isometry3d::Identity(), options, relative_state, relative.sink());
  poseMeasurements(2.0, second, Eigen::Isometry3d::Identity(), options, relative_state, relative.sink());
  ASSERT_EQ(relative.measurements.size(), 2u);
  EXPECT_NEAR(relative.measurements[0].values(0), 0.0, 1e-12);  // the first pose is the origin
  EXPECT_NEAR(relative.measurements[1].values(0), 1.0, 1e-12);
  options.relative = false;
  options.differential = true;
  PoseSensorState differential_state;
  Collected differential;
  poseMeasurements(1.0, first, Eigen::Isometry3d::Identity(), options, differential_state, differential.sink());
  EXPECT_TRUE(differential.measurements.empty());  // the first sample only sets the baseline
  poseMeasurements(2.0, second, Eigen::Isometry3d::Identity(), options, differential_state, differential.sink());
  ASSERT_EQ(differential.measurements.size(), 1u);
  EXPECT_NEAR(differential.value(filter::kVx), 1.0, 1e-9);  // 1 m in 1 s, measured as the twist
}
