#include "wheelchair_localization/ros/chair_model_parameters.h"

#include <limits>

#include "wheelchair_localization/ros/ekf_parameters.h"
#include "wheelchair_localization/ros/parameter_reading.h"

namespace wheelchair_localization
{
namespace ros_interface
{

using chair::MagneticFieldCheckOptions;

namespace
{
constexpr double kInf = std::numeric_limits<double>::infinity();

int sensorId(const std::vector<SensorParameters>& sensors, const std::string& parameter, const std::string& name,
             bool required)
{
  for (std::size_t i = 0; i < sensors.size(); ++i)
  {
    if (sensors[i].name == name)
    {
      return static_cast<int>(i);
    }
  }
  if (required)
  {
    throw ParameterError(parameter, "is '" + name + "', which is not a configured sensor (odom0, imu0, ...)");
  }
  return -1;
}
}  // namespace

chair::ChairModelOptions loadChairModelOptions(const ParameterSource& source,
                                               const std::vector<SensorParameters>& sensors, bool smooth_lagged_data)
{
  // Every default is its options struct's (the headers say why they are what they are).
  chair::ChairModelOptions o;
  chair::WheelOdometryOptions& wheels = o.wheels;
  wheels.diff_drive_constraint = readBool(source, "diff_drive_constraint", wheels.diff_drive_constraint);
  wheels.lateral_velocity_variance =
      readDouble(source, "diff_drive_lateral_velocity_variance", wheels.lateral_velocity_variance, 1e-12, 100.0);
  wheels.prefer_gyro_yaw_rate = readBool(source, "prefer_gyro_yaw_rate", wheels.prefer_gyro_yaw_rate);
  wheels.zero_velocity_updates = readBool(source, "zero_velocity_updates", wheels.zero_velocity_updates);
  wheels.zero_velocity_window_s = readDouble(source, "zero_velocity_window", wheels.zero_velocity_window_s, 0.0, 60.0);
  wheels.zero_velocity_speed_mps =
      readDouble(source, "zero_velocity_speed_threshold", wheels.zero_velocity_speed_mps, 0.0, 1.0);
  wheels.zero_velocity_yaw_rate_radps =
      readDouble(source, "zero_velocity_yaw_rate_threshold", wheels.zero_velocity_yaw_rate_radps, 0.0, 1.0);
  wheels.zero_velocity_variance =
      readDouble(source, "zero_velocity_variance", wheels.zero_velocity_variance, 1e-12, 1.0);
  chair::GyroBiasOptions& gyro = o.gyro_bias;
  gyro.gyro_bias_estimation = readBool(source, "gyro_bias_estimation", gyro.gyro_bias_estimation);
  gyro.gyro_bias_initial_std_radps =
      readDouble(source, "gyro_bias_initial_std", gyro.gyro_bias_initial_std_radps, 1e-9, 10.0);
  gyro.gyro_bias_random_walk = readDouble(source, "gyro_bias_random_walk", gyro.gyro_bias_random_walk, 0.0, 1.0);
  gyro.still_gyro_averaging = readBool(source, "still_gyro_averaging", gyro.still_gyro_averaging);
  chair::CompassOptions& compass = o.compass;
  compass.magnetic_disturbance_rejection =
      readBool(source, "magnetic_disturbance_rejection", compass.magnetic_disturbance_rejection);
  compass.magnetic_disturbance_window_s =
      readDouble(source, "magnetic_disturbance_window", compass.magnetic_disturbance_window_s, 0.05, 600.0);
  compass.magnetic_disturbance_threshold =
      readDouble(source, "magnetic_disturbance_threshold", compass.magnetic_disturbance_threshold, 0.1, kInf);
  compass.gyro_noise_density = readDouble(source, "gyro_noise_density", compass.gyro_noise_density, 0.0, 1.0);
  compass.compass_yaw_noise_rad = readDouble(source, "compass_yaw_noise", compass.compass_yaw_noise_rad, 1e-6, 1.0);
  compass.compass_local_deviation_std_rad =
      readDouble(source, "compass_local_deviation_std", compass.compass_local_deviation_std_rad, 0.0, 1.0);
  compass.disturbed_yaw_std_rad = readDouble(source, "disturbed_yaw_std", compass.disturbed_yaw_std_rad, 0.0, 10.0);
  compass.magnetic_disturbance_recovery_s =
      readDouble(source, "magnetic_disturbance_recovery", compass.magnetic_disturbance_recovery_s, 0.0, 3600.0);
  compass.compass_correlation_time_s =
      readDouble(source, "compass_correlation_time", compass.compass_correlation_time_s, 0.0, 600.0);
  compass.compass_std_floor_rad = readDouble(source, "compass_std_floor", compass.compass_std_floor_rad, 0.0, 3.2);
  compass.compass_correlation_length_m =
      readDouble(source, "compass_correlation_length", compass.compass_correlation_length_m, 0.0, 1000.0);
  compass.compass_offset_std_rad = readDouble(source, "compass_offset_std", compass.compass_offset_std_rad, 0.0, 1.0);
  chair::GpsFixOptions& gps_fix = o.gps;
  gps_fix.gps_bias_estimation = readBool(source, "gps_bias_estimation", gps_fix.gps_bias_estimation);
  gps_fix.gps_bias_time_constant_s =
      readDouble(source, "gps_bias_time_constant", gps_fix.gps_bias_time_constant_s, 1.0, 1e6);
  gps_fix.gps_bias_std_m = readDouble(source, "gps_bias_std", gps_fix.gps_bias_std_m, 0.0, 1000.0);
  gps_fix.gps_white_noise_std_m =
      readDouble(source, "gps_white_noise_std", gps_fix.gps_white_noise_std_m, 1e-3, 1000.0);
  gps_fix.gps_innovation_gate_sigma =
      readDouble(source, "gps_innovation_gate", gps_fix.gps_innovation_gate_sigma, 0.5, kInf);
  gps_fix.gps_datum_at_first_fix = readBool(source, "gps_datum_at_first_fix", gps_fix.gps_datum_at_first_fix);
  gps_fix.jumps.gps_jump_gate_sigma = readDouble(source, "gps_jump_gate", gps_fix.jumps.gps_jump_gate_sigma, 0.5, kInf);
  gps_fix.jumps.gps_jump_max_hold_s =
      readDouble(source, "gps_jump_max_hold", gps_fix.jumps.gps_jump_max_hold_s, 0.0, 3600.0);
  o.gps_latency_limit_s = readDouble(source, "gps_latency_limit", o.gps_latency_limit_s, 0.0, 10.0);
  o.odometry_latency_limit_s = readDouble(source, "odometry_latency_limit", o.odometry_latency_limit_s, 0.0, 1.0);
  o.imu_latency_limit_s = readDouble(source, "imu_latency_limit", o.imu_latency_limit_s, 0.0, 1.0);
  chair::OdometryScaleOptions& scale = o.odometry_scale;
  scale.odometry_scale_estimation = readBool(source, "odometry_scale_estimation", scale.odometry_scale_estimation);
  scale.initial_std = readDouble(source, "odometry_scale_initial_std", scale.initial_std, 1e-6, 0.5);
  scale.random_walk_per_sqrt_s =
      readDouble(source, "odometry_scale_random_walk", scale.random_walk_per_sqrt_s, 0.0, 0.1);
  scale.odometry_yaw_rate_scale_initial_std =
      readDouble(source, "odometry_yaw_rate_scale_initial_std", scale.odometry_yaw_rate_scale_initial_std, 1e-6, 0.5);
  scale.doppler_course = readBool(source, "doppler_course_measurement", scale.doppler_course);
  compass.magnetic_field_check = !readString(source, "chair_magnetic_field_topic", "").empty();
  MagneticFieldCheckOptions& field = compass.magnetic_field;
  field.magnitude_tolerance =
      readDouble(source, "magnetic_field_magnitude_tolerance", field.magnitude_tolerance, 1e-3, 1.0);
  field.dip_tolerance_rad = readDouble(source, "magnetic_field_dip_tolerance", field.dip_tolerance_rad, 1e-3, 1.6);
  field.learning_time_s = readDouble(source, "magnetic_field_learning_time", field.learning_time_s, 0.1, 86400.0);
  if (compass.magnetic_field_check && !compass.magnetic_disturbance_rejection)
  {
    throw ParameterError("chair_magnetic_field_topic",
                         "needs magnetic_disturbance_rejection (the field check is "
                         "part of the compass' disturbance test)");
  }
  o.imu_timeout_s = readDouble(source, "chair_imu_timeout", o.imu_timeout_s, 1e-3, 60.0);
  o.odometry_timeout_s = readDouble(source, "chair_odometry_timeout", o.odometry_timeout_s, 1e-3, 60.0);
  o.gps_timeout_s = readDouble(source, "chair_gps_timeout", o.gps_timeout_s, 0.1, 3600.0);
  const bool needs_odometry = wheels.any() || gyro.gyro_bias_estimation || scale.odometry_scale_estimation;
  const bool needs_imu = gyro.gyro_bias_estimation || compass.magnetic_disturbance_rejection ||
                         compass.compass_offset_std_rad > 0.0 || wheels.prefer_gyro_yaw_rate;
  o.odometry_sensor_id =
      sensorId(sensors, "chair_odometry_sensor", readString(source, "chair_odometry_sensor", "odom0"), needs_odometry);
  o.imu_sensor_id = sensorId(sensors, "chair_imu_sensor", readString(source, "chair_imu_sensor", "imu0"), needs_imu);
  const std::string gps = readString(source, "chair_gps_sensor", "");
  if (gps_fix.gps_bias_estimation && gps.empty())
  {
    throw ParameterError("chair_gps_sensor", "must name the GPS input (e.g. odom1) when gps_bias_estimation is on");
  }
  o.gps_sensor_id = gps.empty() ? -1 : sensorId(sensors, "chair_gps_sensor", gps, true);
  const std::string gps_velocity = readString(source, "chair_gps_velocity_sensor", "");
  if (!gps_velocity.empty() && !scale.odometry_scale_estimation)
  {
    throw ParameterError("chair_gps_velocity_sensor", "is only used by odometry_scale_estimation, which is off");
  }
  o.gps_velocity_sensor_id =
      gps_velocity.empty() ? -1 : sensorId(sensors, "chair_gps_velocity_sensor", gps_velocity, true);
  if (scale.doppler_course && gps_velocity.empty())
  {
    throw ParameterError("doppler_course_measurement",
                         "needs chair_gps_velocity_sensor (the GPS velocity it is a component of)");
  }
  if (o.any() && smooth_lagged_data)
  {
    throw ParameterError("smooth_lagged_data",
                         "cannot be combined with the wheelchair options (a rewind would "
                         "re-apply their stateful models)");
  }
  return o;
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
