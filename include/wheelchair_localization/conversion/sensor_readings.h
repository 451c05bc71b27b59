// One input's message as plain values (what a ROS message says, without ROS), and the measurements the
// filter takes from it given the transform of its frame: orientation, rates and acceleration of an IMU
// carried through its mount to base_link (REP-145), a pose into the world frame (relative or
// differentiated where asked), a twist into base_link with the mount's lever arm. Which state elements
// are fused follows robot_localization's per-sensor `_config`. ROS-free; the subscriber fills the
// readings from its messages and tf.
#ifndef WHEELCHAIR_LOCALIZATION_CONVERSION_SENSOR_READINGS_H
#define WHEELCHAIR_LOCALIZATION_CONVERSION_SENSOR_READINGS_H

#include <functional>
#include <limits>

#include <Eigen/Geometry>

#include "wheelchair_localization/conversion/measurement_conversion.h"
#include "wheelchair_localization/filter/measurement.h"
#include "wheelchair_localization/filter/state_layout.h"

namespace wheelchair_localization
{
namespace conversion
{

// What a sensor's measurements are made with (robot_localization's per-sensor options).
struct SensorConversionOptions
{
  int sensor_id = 0;
  filter::UpdateVector update_vector{};
  bool differential = false;
  bool relative = false;
  double pose_rejection_threshold = std::numeric_limits<double>::max();
  double twist_rejection_threshold = std::numeric_limits<double>::max();
  double linear_acceleration_rejection_threshold = std::numeric_limits<double>::max();
  bool remove_gravitational_acceleration = false;
  double gravity_mps2 = 9.80665;

  // Whether any of the state elements [first, first + count) is to be fused.
  bool wantsAny(int first, int count) const;
};

// sensor_msgs/Imu's content. A quantity the message marks absent (-1 as its covariance's first element)
// has its `_present` false; an orientation that cannot be one (zero or non-finite norm) is not valid.
struct ImuReading
{
  bool orientation_present = false;
  bool orientation_valid = false;
  Eigen::Quaterniond world_from_imu = Eigen::Quaterniond::Identity();
  Eigen::Matrix3d orientation_covariance = Eigen::Matrix3d::Zero();
  bool angular_velocity_present = false;
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();
  Eigen::Matrix3d angular_velocity_covariance = Eigen::Matrix3d::Zero();
  bool linear_acceleration_present = false;
  Eigen::Vector3d linear_acceleration_mps2 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d linear_acceleration_covariance = Eigen::Matrix3d::Zero();
};

// geometry_msgs/PoseWithCovariance's content; `valid` false for an orientation that cannot be one.
struct PoseReading
{
  bool valid = true;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // in the message's frame
  Matrix6d covariance = Matrix6d::Zero();
};

// geometry_msgs/TwistWithCovariance's content, in the sensor's frame: vx vy vz, wx wy wz.
struct TwistReading
{
  Vector6d twist = Vector6d::Zero();
  Matrix6d covariance = Matrix6d::Zero();
};

using MeasurementSink = std::function<void(const filter::Measurement&)>;

// The IMU's orientation, rates and acceleration as measurements of base_link mounted at base_from_imu.
// filter_attitude: the filter's own, which says where "down" is when gravity is to be removed from a
// message without a usable orientation.
void imuMeasurements(double time_s, const ImuReading& reading, const Eigen::Isometry3d& base_from_imu,
                     const Eigen::Quaterniond& filter_attitude, const SensorConversionOptions& options,
                     const MeasurementSink& sink);

// A pose in a frame that lies at world_from_frame, as a measurement of the pose (or, differential, of the
// twist); `state` keeps the relative and differential baselines. Sinks nothing for a differential pose's
// first sample.
void poseMeasurements(double time_s, const PoseReading& reading, const Eigen::Isometry3d& world_from_frame,
                      const SensorConversionOptions& options, PoseSensorState& state, const MeasurementSink& sink);

// A twist of a frame mounted at base_from_sensor as a measurement of base_link's twist.
void twistMeasurements(double time_s, const TwistReading& reading, const Eigen::Isometry3d& base_from_sensor,
                       const SensorConversionOptions& options, const MeasurementSink& sink);

}  // namespace conversion
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_CONVERSION_SENSOR_READINGS_H
