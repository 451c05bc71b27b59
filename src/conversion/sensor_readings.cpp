#include "wheelchair_localization/conversion/sensor_readings.h"

#include <limits>

namespace wheelchair_localization
{
namespace conversion
{

using filter::kAngularVelocityOffset;
using filter::kLinearAccelerationOffset;
using filter::kLinearVelocityOffset;
using filter::kOrientationOffset;
using filter::kPositionOffset;

namespace
{
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The update vector restricted to state elements [first, first + count).
filter::UpdateVector maskRange(const filter::UpdateVector& update_vector, int first, int count)
{
  filter::UpdateVector mask{};
  for (int i = first; i < first + count; ++i)
  {
    mask[i] = update_vector[i];
  }
  return mask;
}
}  // namespace

bool SensorConversionOptions::wantsAny(int first, int count) const
{
  for (int i = first; i < first + count; ++i)
  {
    if (update_vector[i])
    {
      return true;
    }
  }
  return false;
}

void imuMeasurements(double time_s, const ImuReading& reading, const Eigen::Isometry3d& base_from_imu,
                     const Eigen::Quaterniond& filter_attitude, const SensorConversionOptions& options,
                     const MeasurementSink& sink)
{
  const Eigen::Matrix3d r = base_from_imu.rotation();
  const Eigen::Quaterniond base_from_imu_q(r);
  const bool orientation_valid = reading.orientation_present && reading.orientation_valid;
  if (options.wantsAny(kOrientationOffset, 3) && reading.orientation_present)
  {
    Vector6d pose = Vector6d::Constant(kNaN);  // an orientation that cannot be one: rejected and counted
    Matrix6d covariance = Matrix6d::Zero();
    if (orientation_valid)
    {
      // The sensor's world orientation, carried to base_link through the mount (REP-145).
      const Eigen::Quaterniond world_from_base = reading.world_from_imu * base_from_imu_q.conjugate();
      pose = poseVector(Eigen::Isometry3d(world_from_base));
    }
    covariance.bottomRightCorner<3, 3>() = r * reading.orientation_covariance * r.transpose();
    sink(filter::selectMeasurement(time_s, options.sensor_id, kPositionOffset, pose, covariance,
                                   maskRange(options.update_vector, kOrientationOffset, 3),
                                   options.pose_rejection_threshold));
  }
  if (options.wantsAny(kAngularVelocityOffset, 3) && reading.angular_velocity_present)
  {
    Vector6d twist = Vector6d::Zero();
    Matrix6d covariance = Matrix6d::Zero();
    twist.tail<3>() = r * reading.angular_velocity_radps;
    covariance.bottomRightCorner<3, 3>() = r * reading.angular_velocity_covariance * r.transpose();
    sink(filter::selectMeasurement(time_s, options.sensor_id, kLinearVelocityOffset, twist, covariance,
                                   maskRange(options.update_vector, kAngularVelocityOffset, 3),
                                   options.twist_rejection_threshold));
  }
  if (options.wantsAny(kLinearAccelerationOffset, 3) && reading.linear_acceleration_present)
  {
    Eigen::Vector3d acceleration = reading.linear_acceleration_mps2;
    if (options.remove_gravitational_acceleration)
    {
      // Without a usable orientation in the message, the filter's own attitude (carried through the mount)
      // says where "down" is.
      const Eigen::Quaterniond attitude =
          orientation_valid ? reading.world_from_imu : filter_attitude * base_from_imu_q;
      acceleration = removeGravity(acceleration, attitude, options.gravity_mps2);
    }
    const Eigen::Vector3d acceleration_base = r * acceleration;
    const Eigen::Matrix3d covariance = r * reading.linear_acceleration_covariance * r.transpose();
    sink(filter::selectMeasurement(time_s, options.sensor_id, kLinearAccelerationOffset, acceleration_base, covariance,
                                   options.update_vector, options.linear_acceleration_rejection_threshold));
  }
}

void poseMeasurements(double time_s, const PoseReading& reading, const Eigen::Isometry3d& world_from_frame,
                      const SensorConversionOptions& options, PoseSensorState& state, const MeasurementSink& sink)
{
  Eigen::Isometry3d pose_world = Eigen::Isometry3d::Identity();
  Matrix6d covariance = rotateCovariance(reading.covariance, world_from_frame.rotation());
  if (reading.valid)
  {
    pose_world = world_from_frame * reading.pose;
  }
  else
  {
    covariance.setConstant(kNaN);  // rejected and counted by the filter
  }
  if (options.differential)
  {
    Vector6d twist;
    Matrix6d twist_covariance;
    if (state.differentiate(time_s, pose_world, covariance, twist, twist_covariance))
    {
      // The pose flags select which twist elements the differences measure.
      filter::UpdateVector shifted{};
      for (int i = 0; i < 6; ++i)
      {
        shifted[kLinearVelocityOffset + i] = options.update_vector[kPositionOffset + i];
      }
      sink(filter::selectMeasurement(time_s, options.sensor_id, kLinearVelocityOffset, twist, twist_covariance, shifted,
                                     options.pose_rejection_threshold));
    }
    return;
  }
  if (options.relative)
  {
    pose_world = state.makeRelative(pose_world);
  }
  sink(filter::selectMeasurement(time_s, options.sensor_id, kPositionOffset, poseVector(pose_world), covariance,
                                 options.update_vector, options.pose_rejection_threshold));
}

void twistMeasurements(double time_s, const TwistReading& reading, const Eigen::Isometry3d& base_from_sensor,
                       const SensorConversionOptions& options, const MeasurementSink& sink)
{
  Vector6d twist_base;
  Matrix6d covariance_base;
  twistInBaseFrame(base_from_sensor, reading.twist, reading.covariance, twist_base, covariance_base);
  sink(filter::selectMeasurement(time_s, options.sensor_id, kLinearVelocityOffset, twist_base, covariance_base,
                                 options.update_vector, options.twist_rejection_threshold));
}

}  // namespace conversion
}  // namespace wheelchair_localization
