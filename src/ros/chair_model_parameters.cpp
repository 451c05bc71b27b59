#include "wheelchair_localization/ros/chair_model_parameters.h"

#include <limits>

#include "wheelchair_localization/ros/ekf_parameters.h"
#include "wheelchair_localization/ros/parameter_reading.h"

namespace wheelchair_localization
{
namespace ros_interface
{

const std::set<std::string> kChairModelParameterNames = {
  "diff_drive_constraint",
  "diff_drive_lateral_velocity_variance",
  "prefer_gyro_yaw_rate",
  "zero_velocity_updates",
  "zero_velocity_window",
  "zero_velocity_speed_threshold",
  "zero_velocity_yaw_rate_threshold",
  "zero_velocity_variance",
  "gyro_bias_estimation",
  "gyro_bias_initial_std",
  "gyro_bias_random_walk",
  "magnetic_disturbance_rejection",
  "magnetic_disturbance_window",
  "magnetic_disturbance_threshold",
  "magnetic_disturbance_recovery",
  "gyro_noise_density",
  "compass_yaw_noise",
  "compass_local_deviation_std",
  "compass_correlation_time",
  "compass_correlation_length",
  "compass_std_floor",
  "disturbed_yaw_std",
  "gps_bias_estimation",
  "gps_bias_time_constant",
  "gps_bias_std",
  "gps_white_noise_std",
  "gps_innovation_gate",
  "gps_latency_limit",
  "odometry_latency_limit",
  "imu_latency_limit",
  "odometry_scale_estimation",
  "odometry_scale_initial_std",
  "odometry_scale_random_walk",
  "odometry_yaw_rate_scale_initial_std",
  "chair_odometry_sensor",
  "chair_imu_sensor",
  "chair_gps_sensor",
  "chair_gps_velocity_sensor",
  "chair_imu_timeout",
  "chair_odometry_timeout",
  "chair_gps_timeout",
  "chair_magnetic_field_topic",
  "magnetic_field_magnitude_tolerance",
  "magnetic_field_dip_tolerance",
  "magnetic_field_learning_time",
};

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
  chair::ChairModelOptions o;
  o.diff_drive_constraint = readBool(source, "diff_drive_constraint", false);
  o.lateral_velocity_variance = readDouble(source, "diff_drive_lateral_velocity_variance", 1e-4, 1e-12, 100.0);
  o.prefer_gyro_yaw_rate = readBool(source, "prefer_gyro_yaw_rate", false);
  o.zero_velocity_updates = readBool(source, "zero_velocity_updates", false);
  o.zero_velocity_window_s = readDouble(source, "zero_velocity_window", 0.5, 0.0, 60.0);
  o.zero_velocity_speed_mps = readDouble(source, "zero_velocity_speed_threshold", 0.005, 0.0, 1.0);
  o.zero_velocity_yaw_rate_radps = readDouble(source, "zero_velocity_yaw_rate_threshold", 0.003, 0.0, 1.0);
  o.zero_velocity_variance = readDouble(source, "zero_velocity_variance", 1e-6, 1e-12, 1.0);
  o.gyro_bias_estimation = readBool(source, "gyro_bias_estimation", false);
  o.gyro_bias_initial_std_radps = readDouble(source, "gyro_bias_initial_std", 0.01, 1e-9, 10.0);
  o.gyro_bias_random_walk = readDouble(source, "gyro_bias_random_walk", 2e-6, 0.0, 1.0);
  o.magnetic_disturbance_rejection = readBool(source, "magnetic_disturbance_rejection", false);
  o.magnetic_disturbance_window_s = readDouble(source, "magnetic_disturbance_window", 2.0, 0.05, 600.0);
  o.magnetic_disturbance_threshold = readDouble(source, "magnetic_disturbance_threshold", 10.83, 0.1, kInf);
  o.gyro_noise_density = readDouble(source, "gyro_noise_density", 1.2e-7, 0.0, 1.0);
  o.compass_yaw_noise_rad = readDouble(source, "compass_yaw_noise", 0.02, 1e-6, 1.0);
  o.compass_local_deviation_std_rad = readDouble(source, "compass_local_deviation_std", 0.0524, 0.0, 1.0);
  o.disturbed_yaw_std_rad = readDouble(source, "disturbed_yaw_std", 1.0, 0.0, 10.0);
  o.magnetic_disturbance_recovery_s = readDouble(source, "magnetic_disturbance_recovery", 10.0, 0.0, 3600.0);
  o.compass_correlation_time_s = readDouble(source, "compass_correlation_time", 0.0, 0.0, 600.0);
  o.compass_std_floor_rad = readDouble(source, "compass_std_floor", 0.0, 0.0, 3.2);
  o.compass_correlation_length_m =
      readDouble(source, "compass_correlation_length", o.compass_correlation_length_m, 0.0, 1000.0);
  o.gps_bias_estimation = readBool(source, "gps_bias_estimation", false);
  o.gps_bias_time_constant_s = readDouble(source, "gps_bias_time_constant", 300.0, 1.0, 1e6);
  o.gps_bias_std_m = readDouble(source, "gps_bias_std", 2.0, 0.0, 1000.0);
  o.gps_white_noise_std_m = readDouble(source, "gps_white_noise_std", 0.5, 1e-3, 1000.0);
  o.gps_innovation_gate_sigma = readDouble(source, "gps_innovation_gate", 4.0, 0.5, kInf);
  o.gps_latency_limit_s = readDouble(source, "gps_latency_limit", 0.5, 0.0, 10.0);
  o.odometry_latency_limit_s = readDouble(source, "odometry_latency_limit", 0.1, 0.0, 1.0);
  o.imu_latency_limit_s = readDouble(source, "imu_latency_limit", o.imu_latency_limit_s, 0.0, 1.0);
  o.odometry_scale_estimation = readBool(source, "odometry_scale_estimation", false);
  o.odometry_scale.initial_std = readDouble(source, "odometry_scale_initial_std", 0.02, 1e-6, 0.5);
  o.odometry_scale.random_walk_per_sqrt_s = readDouble(source, "odometry_scale_random_walk", 1e-5, 0.0, 0.1);
  // The defaults are the options struct's (chair_model.h says why they are what they are).
  o.magnetic_field_check = !readString(source, "chair_magnetic_field_topic", "").empty();
  MagneticFieldCheckOptions& field = o.magnetic_field;
  field.magnitude_tolerance =
      readDouble(source, "magnetic_field_magnitude_tolerance", field.magnitude_tolerance, 1e-3, 1.0);
  field.dip_tolerance_rad = readDouble(source, "magnetic_field_dip_tolerance", field.dip_tolerance_rad, 1e-3, 1.6);
  field.learning_time_s = readDouble(source, "magnetic_field_learning_time", field.learning_time_s, 0.1, 86400.0);
  if (o.magnetic_field_check && !o.magnetic_disturbance_rejection)
  {
    throw ParameterError("chair_magnetic_field_topic", "needs magnetic_disturbance_rejection (the field check is "
                                                       "part of the compass' disturbance test)");
  }
  o.odometry_yaw_rate_scale_initial_std =
      readDouble(source, "odometry_yaw_rate_scale_initial_std", o.odometry_yaw_rate_scale_initial_std, 1e-6, 0.5);
  o.imu_timeout_s = readDouble(source, "chair_imu_timeout", o.imu_timeout_s, 1e-3, 60.0);
  o.odometry_timeout_s = readDouble(source, "chair_odometry_timeout", o.odometry_timeout_s, 1e-3, 60.0);
  o.gps_timeout_s = readDouble(source, "chair_gps_timeout", o.gps_timeout_s, 0.1, 3600.0);
  const bool needs_odometry = o.diff_drive_constraint || o.prefer_gyro_yaw_rate || o.zero_velocity_updates ||
                              o.gyro_bias_estimation || o.odometry_scale_estimation;
  const bool needs_imu = o.gyro_bias_estimation || o.magnetic_disturbance_rejection || o.prefer_gyro_yaw_rate;
  o.odometry_sensor_id =
      sensorId(sensors, "chair_odometry_sensor", readString(source, "chair_odometry_sensor", "odom0"), needs_odometry);
  o.imu_sensor_id = sensorId(sensors, "chair_imu_sensor", readString(source, "chair_imu_sensor", "imu0"), needs_imu);
  const std::string gps = readString(source, "chair_gps_sensor", "");
  if (o.gps_bias_estimation && gps.empty())
  {
    throw ParameterError("chair_gps_sensor", "must name the GPS input (e.g. odom1) when gps_bias_estimation is on");
  }
  o.gps_sensor_id = gps.empty() ? -1 : sensorId(sensors, "chair_gps_sensor", gps, true);
  const std::string gps_velocity = readString(source, "chair_gps_velocity_sensor", "");
  if (!gps_velocity.empty() && !o.odometry_scale_estimation)
  {
    throw ParameterError("chair_gps_velocity_sensor", "is only used by odometry_scale_estimation, which is off");
  }
  o.gps_velocity_sensor_id =
      gps_velocity.empty() ? -1 : sensorId(sensors, "chair_gps_velocity_sensor", gps_velocity, true);
  if (o.any() && smooth_lagged_data)
  {
    throw ParameterError("smooth_lagged_data", "cannot be combined with the wheelchair options (a rewind would "
                                               "re-apply their stateful models)");
  }
  return o;
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
