// The wheelchair model's parameters without a master: each default is its options struct's, every value
// reaches its model's options, and a value out of range or a missing companion stops the load naming
// the parameter.
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "parameter_test_support.h"
#include "wheelchair_localization/ros/ekf_parameters.h"
#include "wheelchair_localization/ros/parameter_reading.h"
#include "wheelchair_localization/ros/yaml_parameters.h"

namespace wl = wheelchair_localization::ros_interface;
namespace chair = wheelchair_localization::chair;

namespace
{

const char* const kWheelsImuAndGps =
    "odom0: wheel/odom\n"
    "odom0_config: [false, false, false, false, false, false, true, false, false, false, false, true,"
    " false, false, false]\n"
    "imu0: imu/data\n"
    "imu0_config: [false, false, false, false, false, true, false, false, false, false, false, true,"
    " false, false, false]\n"
    "odom1: odometry/gps\n"
    "odom1_config: [true, true, false, false, false, false, false, false, false, false, false, false,"
    " false, false, false]\n"
    "twist0: gps/vel\n"
    "twist0_config: [false, false, false, false, false, false, true, true, false, false, false, false,"
    " false, false, false]\n";

chair::ChairModelOptions load(const std::string& yaml)
{
  std::vector<std::string> ignored;
  const std::string all = std::string(kWheelsImuAndGps) + yaml;
  return wl::loadEkfNodeParameters(wl::TreeParameterSource(wl::parseYamlParameters(all)), ignored).chair_model;
}

std::string refusedName(const std::string& yaml)
{
  return wheelchair_localization::parameter_test::refusedParameter([&] { load(yaml); });
}

}  // namespace

TEST(ChairModelParameters, EachDefaultIsItsOptionsStruct)
{
  const chair::ChairModelOptions loaded = load("");
  const chair::ChairModelOptions defaults;
  EXPECT_FALSE(loaded.any());
#define EXPECT_DEFAULT(member) EXPECT_EQ(loaded.member, defaults.member) << #member
  EXPECT_DEFAULT(wheels.lateral_velocity_variance);
  EXPECT_DEFAULT(wheels.zero_velocity_window_s);
  EXPECT_DEFAULT(wheels.zero_velocity_speed_mps);
  EXPECT_DEFAULT(wheels.zero_velocity_yaw_rate_radps);
  EXPECT_DEFAULT(wheels.zero_velocity_variance);
  EXPECT_DEFAULT(gyro_bias.gyro_bias_initial_std_radps);
  EXPECT_DEFAULT(gyro_bias.gyro_bias_random_walk);
  EXPECT_DEFAULT(compass.magnetic_disturbance_window_s);
  EXPECT_DEFAULT(compass.magnetic_disturbance_threshold);
  EXPECT_DEFAULT(compass.magnetic_disturbance_recovery_s);
  EXPECT_DEFAULT(compass.gyro_noise_density);
  EXPECT_DEFAULT(compass.compass_yaw_noise_rad);
  EXPECT_DEFAULT(compass.compass_local_deviation_std_rad);
  EXPECT_DEFAULT(compass.disturbed_yaw_std_rad);
  EXPECT_DEFAULT(compass.compass_correlation_time_s);
  EXPECT_DEFAULT(compass.compass_correlation_length_m);
  EXPECT_DEFAULT(compass.compass_offset_std_rad);
  EXPECT_DEFAULT(compass.compass_std_floor_rad);
  EXPECT_DEFAULT(compass.magnetic_field.magnitude_tolerance);
  EXPECT_DEFAULT(compass.magnetic_field.dip_tolerance_rad);
  EXPECT_DEFAULT(compass.magnetic_field.learning_time_s);
  EXPECT_DEFAULT(gps.gps_bias_time_constant_s);
  EXPECT_DEFAULT(gps.gps_bias_std_m);
  EXPECT_DEFAULT(gps.gps_white_noise_std_m);
  EXPECT_DEFAULT(gps.gps_innovation_gate_sigma);
  EXPECT_DEFAULT(gps.gps_datum_at_first_fix);
  EXPECT_DEFAULT(gps.jumps.gps_jump_gate_sigma);
  EXPECT_DEFAULT(gps.jumps.gps_jump_max_hold_s);
  EXPECT_DEFAULT(odometry_scale.initial_std);
  EXPECT_DEFAULT(odometry_scale.random_walk_per_sqrt_s);
  EXPECT_DEFAULT(odometry_scale.odometry_yaw_rate_scale_initial_std);
  EXPECT_DEFAULT(odometry_scale.doppler_course);
  EXPECT_DEFAULT(gps_latency_limit_s);
  EXPECT_DEFAULT(odometry_latency_limit_s);
  EXPECT_DEFAULT(imu_latency_limit_s);
  EXPECT_DEFAULT(imu_timeout_s);
  EXPECT_DEFAULT(odometry_timeout_s);
  EXPECT_DEFAULT(gps_timeout_s);
#undef EXPECT_DEFAULT
  EXPECT_EQ(loaded.odometry_sensor_id, 0);  // chair_odometry_sensor: odom0
  EXPECT_EQ(loaded.imu_sensor_id, 2);       // chair_imu_sensor: imu0, after odom0 and odom1
  EXPECT_EQ(loaded.gps_sensor_id, -1);
  EXPECT_EQ(loaded.gps_velocity_sensor_id, -1);
}

TEST(ChairModelParameters, ACompassOffsetAloneSwitchesTheModelOnWithTheImu)
{
  // The offset is a state the compass' yaw (the IMU's) is a measurement of: set alone it needs the model.
  const chair::ChairModelOptions o = load("compass_offset_std: 0.0175\n");
  EXPECT_TRUE(o.any());
  EXPECT_EQ(refusedName("compass_offset_std: 0.0175\nchair_imu_sensor: imu7\n"), "chair_imu_sensor");
  EXPECT_TRUE(chair::biasStateOptions(o).models[wheelchair_localization::filter::kCompassOffset].enabled);
}

TEST(ChairModelParameters, TheDopplerCourseNeedsTheGpsVelocityInput)
{
  // It is a second row of the Doppler ground speed: without that input it would silently do nothing.
  EXPECT_EQ(refusedName("odometry_scale_estimation: true\ndoppler_course_measurement: true\n"),
            "doppler_course_measurement");
  EXPECT_TRUE(load("odometry_scale_estimation: true\nchair_gps_velocity_sensor: twist0\n"
                   "doppler_course_measurement: true\n")
                  .odometry_scale.doppler_course);
}

TEST(ChairModelParameters, EveryValueReachesItsModelsOptions)
{
  const chair::ChairModelOptions o = load(
      "diff_drive_constraint: true\nzero_velocity_updates: true\nzero_velocity_window: 1.0\n"
      "gyro_bias_estimation: true\ngyro_bias_initial_std: 0.004\nmagnetic_disturbance_rejection: true\n"
      "compass_std_floor: 0.15\ncompass_correlation_length: 2.0\nchair_magnetic_field_topic: imu/mag\n"
      "magnetic_field_dip_tolerance: 0.1\ngps_bias_estimation: true\ngps_bias_std: 3.0\nchair_gps_sensor: odom1\n"
      "odometry_scale_estimation: true\nodometry_scale_initial_std: 0.01\nchair_gps_velocity_sensor: twist0\n"
      "chair_gps_timeout: 5.0\nimu_latency_limit: 0.1\ngps_datum_at_first_fix: false\ngps_jump_gate: 5.0\n"
      "gps_jump_max_hold: 0\ncompass_offset_std: 0.0175\ndoppler_course_measurement: true\n");
  EXPECT_TRUE(o.wheels.diff_drive_constraint);
  EXPECT_TRUE(o.wheels.zero_velocity_updates);
  EXPECT_EQ(o.wheels.zero_velocity_window_s, 1.0);
  EXPECT_TRUE(o.gyro_bias.gyro_bias_estimation);
  EXPECT_EQ(o.gyro_bias.gyro_bias_initial_std_radps, 0.004);
  EXPECT_TRUE(o.compass.magnetic_disturbance_rejection);
  EXPECT_EQ(o.compass.compass_std_floor_rad, 0.15);
  EXPECT_EQ(o.compass.compass_correlation_length_m, 2.0);
  EXPECT_EQ(o.compass.compass_offset_std_rad, 0.0175);
  EXPECT_TRUE(o.compass.magnetic_field_check);
  EXPECT_EQ(o.compass.magnetic_field.dip_tolerance_rad, 0.1);
  EXPECT_TRUE(o.gps.gps_bias_estimation);
  EXPECT_EQ(o.gps.gps_bias_std_m, 3.0);
  EXPECT_FALSE(o.gps.gps_datum_at_first_fix);
  EXPECT_EQ(o.gps.jumps.gps_jump_gate_sigma, 5.0);
  EXPECT_EQ(o.gps.jumps.gps_jump_max_hold_s, 0.0);
  EXPECT_EQ(o.gps_sensor_id, 1);
  EXPECT_TRUE(o.odometry_scale.odometry_scale_estimation);
  EXPECT_EQ(o.odometry_scale.initial_std, 0.01);
  EXPECT_EQ(o.gps_velocity_sensor_id, 3);
  EXPECT_TRUE(o.odometry_scale.doppler_course);
  EXPECT_EQ(o.gps_timeout_s, 5.0);
  EXPECT_EQ(o.imu_latency_limit_s, 0.1);
}

TEST(ChairModelParameters, AValueOutOfRangeIsRefusedByName)
{
  const std::vector<std::pair<std::string, std::string>> bad = {
    { "diff_drive_lateral_velocity_variance", "0" },
    { "zero_velocity_window", "-1" },
    { "zero_velocity_speed_threshold", "2" },
    { "zero_velocity_variance", "0" },
    { "gyro_bias_initial_std", "0" },
    { "gyro_bias_random_walk", "-1e-6" },
    { "magnetic_disturbance_window", "0.01" },
    { "magnetic_disturbance_threshold", "0" },
    { "gyro_noise_density", "-1" },
    { "compass_yaw_noise", "0" },
    { "compass_local_deviation_std", "2" },
    { "disturbed_yaw_std", "11" },
    { "magnetic_disturbance_recovery", "-1" },
    { "compass_correlation_time", "601" },
    { "compass_std_floor", "4" },
    { "compass_correlation_length", "-1" },
    { "compass_offset_std", "1.5" },
    { "gps_bias_time_constant", "0.5" },
    { "gps_bias_std", "-1" },
    { "gps_white_noise_std", "0" },
    { "gps_innovation_gate", "0.1" },
    { "gps_jump_gate", "0.1" },
    { "gps_jump_max_hold", "-1" },
    { "gps_latency_limit", "11" },
    { "odometry_latency_limit", "2" },
    { "imu_latency_limit", "2" },
    { "odometry_scale_initial_std", "0.6" },
    { "odometry_scale_random_walk", "1" },
    { "odometry_yaw_rate_scale_initial_std", "0" },
    { "magnetic_field_magnitude_tolerance", "2" },
    { "magnetic_field_dip_tolerance", "2" },
    { "magnetic_field_learning_time", "0" },
    { "chair_imu_timeout", "0" },
    { "chair_odometry_timeout", "61" },
    { "chair_gps_timeout", "0" },
    { "zero_velocity_updates", "3" },
    { "gps_bias_std", "far" },
  };
  for (const auto& entry : bad)
  {
    EXPECT_EQ(refusedName(entry.first + ": " + entry.second + "\n"), entry.first) << entry.second;
  }
}

TEST(ChairModelParameters, AnOptionWithoutWhatItNeedsIsRefusedByName)
{
  EXPECT_EQ(refusedName("chair_magnetic_field_topic: imu/mag\n"), "chair_magnetic_field_topic");
  EXPECT_EQ(refusedName("gps_bias_estimation: true\n"), "chair_gps_sensor");
  EXPECT_EQ(refusedName("gps_bias_estimation: true\nchair_gps_sensor: odom7\n"), "chair_gps_sensor");
  EXPECT_EQ(refusedName("chair_gps_velocity_sensor: twist0\n"), "chair_gps_velocity_sensor");
  EXPECT_EQ(refusedName("zero_velocity_updates: true\nchair_odometry_sensor: odom5\n"), "chair_odometry_sensor");
  EXPECT_EQ(refusedName("diff_drive_constraint: true\nsmooth_lagged_data: true\n"), "smooth_lagged_data");
  EXPECT_EQ(refusedName("gps_bias_estimation: true\nchair_gps_sensor: odom1\n"), "");
}
