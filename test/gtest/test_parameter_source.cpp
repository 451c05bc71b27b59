// Parameters without a master: YAML read as rosparam types it, the tree source,
// and ekf_node's parameters loaded, validated and reported from it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "parameter_test_support.h"
#include "wheelchair_localization/ros/ekf_parameters.h"
#include "wheelchair_localization/ros/parameter_reading.h"
#include "wheelchair_localization/ros/yaml_parameters.h"

namespace wl = wheelchair_localization::ros_interface;
using XmlRpc::XmlRpcValue;

namespace
{

// Wheel odometry (vx, vyaw) and an IMU (yaw, yaw rate), as the chair's filters read them.
const char* const kWheelsAndImu =
    "odom0: wheel/odom\n"
    "odom0_config: [false, false, false, false, false, false,\n"
    "               true, false, false, false, false, true,\n"
    "               false, false, false]\n"
    "imu0: imu/data\n"
    "imu0_config: [false, false, false, false, false, true,\n"
    "              false, false, false, false, false, true,\n"
    "              false, false, false]\n";

wl::EkfNodeParameters load(const std::string& yaml, std::vector<std::string>* ignored = nullptr)
{
  std::vector<std::string> unused;
  return wl::loadEkfNodeParameters(wl::TreeParameterSource(wl::parseYamlParameters(yaml)), ignored ? *ignored : unused);
}

std::string parameterErrorName(const std::string& yaml)
{
  return wheelchair_localization::parameter_test::refusedParameter([&] { load(yaml); });
}

}  // namespace

TEST(YamlParameters, ScalarsAreTypedAsRosparamTypesThem)
{
  EXPECT_EQ(wl::yamlScalar("3", false).getType(), XmlRpcValue::TypeInt);
  EXPECT_EQ(wl::yamlScalar("-12", false).getType(), XmlRpcValue::TypeInt);
  EXPECT_EQ(wl::yamlScalar("0.5", false).getType(), XmlRpcValue::TypeDouble);
  EXPECT_DOUBLE_EQ(static_cast<double>(wl::yamlScalar("1.5e-3", false)), 1.5e-3);
  // YAML 1.1: an exponent needs a dot and a sign to make a float; robot_localization's users write "1e-9"
  // anyway, and parameter reading accepts such strings as numbers.
  EXPECT_EQ(wl::yamlScalar("1e-9", false).getType(), XmlRpcValue::TypeString);
  EXPECT_TRUE(static_cast<bool>(wl::yamlScalar("true", false)));
  EXPECT_TRUE(static_cast<bool>(wl::yamlScalar("yes", false)));
  EXPECT_FALSE(static_cast<bool>(wl::yamlScalar("Off", false)));
  EXPECT_EQ(wl::yamlScalar("true", true).getType(), XmlRpcValue::TypeString);  // quoted
  EXPECT_EQ(static_cast<std::string>(wl::yamlScalar("odom", false)), "odom");
  EXPECT_TRUE(std::isinf(static_cast<double>(wl::yamlScalar("-.inf", false))));
}

TEST(YamlParameters, MappingsAndListsBecomeStructsAndArrays)
{
  const wl::TreeParameterSource source(wl::parseYamlParameters("a: {b: 2, c: [1, 2.5, x]}\nd: false\n"));
  XmlRpcValue value;
  ASSERT_TRUE(source.fetch("a/b", value));
  EXPECT_EQ(static_cast<int>(value), 2);
  ASSERT_TRUE(source.fetch("a/c", value));
  ASSERT_EQ(value.size(), 3);
  EXPECT_EQ(value[1].getType(), XmlRpcValue::TypeDouble);
  EXPECT_TRUE(source.has("d"));
  EXPECT_FALSE(source.has("a/x"));
  EXPECT_FALSE(source.has("d/e"));
  std::vector<std::string> names = source.names();
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{ "a/b", "a/c", "d" }));
}

TEST(YamlParameters, BadDocumentsAreClearErrors)
{
  EXPECT_THROW(wl::parseYamlParameters("a: [1, 2"), wl::YamlParameterError);
  EXPECT_THROW(wl::parseYamlParameters("- 1\n- 2\n"), wl::YamlParameterError);
  EXPECT_THROW(wl::parseYamlParameters("a:\n"), wl::YamlParameterError);  // a null
  EXPECT_THROW(wl::loadYamlParameterFile("/nonexistent/ekf.yaml"), wl::YamlParameterError);
  EXPECT_EQ(wl::TreeParameterSource(wl::parseYamlParameters("")).names().size(), 0u);
}

TEST(TreeParameterSource, SetReplacesAndNests)
{
  wl::TreeParameterSource source;
  source.set("frequency", XmlRpcValue(10.0));
  source.set("frequency", XmlRpcValue(20.0));
  source.set("a/b/c", XmlRpcValue(1));
  XmlRpcValue value;
  ASSERT_TRUE(source.fetch("frequency", value));
  EXPECT_DOUBLE_EQ(static_cast<double>(value), 20.0);
  EXPECT_TRUE(source.has("a/b/c"));
}

TEST(EkfParametersWithoutMaster, DefaultsAreRobotLocalizations)
{
  const wl::EkfNodeParameters p = load("");
  EXPECT_DOUBLE_EQ(p.frequency_hz, 30.0);
  EXPECT_FALSE(p.two_d_mode);
  EXPECT_EQ(p.world_frame, "odom");
  EXPECT_TRUE(p.sensors.empty());
  EXPECT_FALSE(p.chair_model.any());
}

TEST(EkfParametersWithoutMaster, SensorsAreReadInOrder)
{
  const wl::EkfNodeParameters p = load(kWheelsAndImu);
  ASSERT_EQ(p.sensors.size(), 2u);
  EXPECT_EQ(p.sensors[0].topic, "wheel/odom");
  EXPECT_TRUE(p.sensors[0].update_vector[6]);
  EXPECT_EQ(p.sensors[1].name, "imu0");
}

TEST(EkfParametersWithoutMaster, BadValuesNameTheParameter)
{
  EXPECT_EQ(parameterErrorName("frequency: -1"), "frequency");
  EXPECT_EQ(parameterErrorName("frequency: fast"), "frequency");
  EXPECT_EQ(parameterErrorName("two_d_mode: 3"), "two_d_mode");
  EXPECT_EQ(parameterErrorName("odom0: wheel/odom\nodom0_config: [true, false]"), "odom0_config");
}

TEST(EkfParametersWithoutMaster, TheEventLoopIsOneOfTwoNamed)
{
  EXPECT_EQ(load("").event_loop, wl::EventLoop::kNetworkThread);
  EXPECT_EQ(load("event_loop: roscpp").event_loop, wl::EventLoop::kRoscpp);
  EXPECT_EQ(load("event_loop: network_thread").event_loop, wl::EventLoop::kNetworkThread);
  EXPECT_EQ(parameterErrorName("event_loop: timer"), "event_loop");
  EXPECT_EQ(parameterErrorName("event_loop: 1"), "event_loop");
  try
  {
    load("event_loop: Roscpp");
    FAIL() << "a misspelt loop was accepted";
  }
  catch (const wl::ParameterError& error)
  {
    EXPECT_NE(std::string(error.what()).find("'network_thread' or 'roscpp'"), std::string::npos) << error.what();
  }
}

TEST(EkfParametersWithoutMaster, UnknownNamesAreReported)
{
  std::vector<std::string> ignored;
  load("frequency: 30\nfrequncy: 30\n", &ignored);
  ASSERT_EQ(ignored.size(), 1u);
  EXPECT_NE(ignored[0].find("frequncy"), std::string::npos);
}

TEST(EkfParametersWithoutMaster, WhatTheLoadersReadIsKnownAndNothingElse)
{
  // No list of names: what robot_localization's, the sensors' and the wheelchair model's loaders asked for is
  // known; a misspelt option, an unknown sensor suffix and a gap in the sensor numbering are reported.
  std::vector<std::string> ignored;
  load(std::string(kWheelsAndImu) +
           "zero_velocity_updates: true\nzero_velocity_update: true\n"
           "odom0_nodelay: true\nodom0_bogus: 1\nodom2: other/odom\n"
           "use_control: true\ndisabled_at_startup: false\n",
       &ignored);
  std::sort(ignored.begin(), ignored.end());
  ASSERT_EQ(ignored.size(), 4u);
  EXPECT_EQ(ignored[0].rfind("odom0_bogus: not a parameter", 0), 0u) << ignored[0];
  EXPECT_EQ(ignored[1].rfind("odom2: sensor numbering must be contiguous", 0), 0u) << ignored[1];
  EXPECT_EQ(ignored[2].rfind("use_control: a robot_localization parameter ekf_node does not support", 0), 0u)
      << ignored[2];
  EXPECT_EQ(ignored[3].rfind("zero_velocity_update: not a parameter", 0), 0u) << ignored[3];
}

TEST(EkfParametersWithoutMaster, TheShippedConfigurationsLoad)
{
  const std::string config = std::string(WHEELCHAIR_CONFIG_DIR) + "/";
  for (const char* name : { "ekf_odom.yaml", "ekf_map.yaml", "ekf_odom_chair.yaml", "ekf_odom_chair_indoor.yaml",
                            "ekf_map_chair.yaml", "jackal_regression.yaml" })
  {
    std::vector<std::string> ignored;
    EXPECT_NO_THROW(
        wl::loadEkfNodeParameters(wl::TreeParameterSource(wl::loadYamlParameterFile(config + name)), ignored))
        << name;
    EXPECT_TRUE(ignored.empty()) << name << ": " << (ignored.empty() ? "" : ignored[0]);
  }
}

TEST(EkfParametersWithoutMaster, TheChairsBiasesReachTheFilterAsStates)
{
  const std::string sensors = kWheelsAndImu;
  EXPECT_EQ(parameterErrorName(sensors + "compass_correlation_length: -1\n"), "compass_correlation_length");
  EXPECT_EQ(parameterErrorName(sensors + "odometry_scale_initial_std: 0\n"), "odometry_scale_initial_std");
  // The scale needs no GPS: unobserved, it still grows the position's covariance with the distance.
  std::vector<std::string> ignored;
  const wl::EkfNodeParameters p = load(sensors +
                                           "gyro_bias_estimation: true\nodometry_scale_estimation: true\n"
                                           "gyro_bias_initial_std: 0.003\nodometry_yaw_rate_scale_initial_std: 0.04\n"
                                           "bias_states: true\n",
                                       &ignored);
  // The biases are always states now: the old switch is reported as not a parameter, not obeyed silently.
  ASSERT_EQ(ignored.size(), 1u);
  EXPECT_EQ(ignored[0].rfind("bias_states:", 0), 0u) << ignored[0];
  const wheelchair_localization::filter::EkfOptions options = p.ekfOptions();
  using wheelchair_localization::filter::kGpsBiasX;
  using wheelchair_localization::filter::kGyroBiasYaw;
  using wheelchair_localization::filter::kOdometryYawRateScale;
  EXPECT_TRUE(options.bias_states.models[kGyroBiasYaw].enabled);
  EXPECT_DOUBLE_EQ(options.bias_states.models[kGyroBiasYaw].initial_std, 0.003);
  EXPECT_DOUBLE_EQ(options.bias_states.models[kOdometryYawRateScale].initial_std, 0.04);
  EXPECT_FALSE(options.bias_states.models[kGpsBiasX].enabled);
  EXPECT_FALSE(load(sensors + "zero_velocity_updates: true\n").ekfOptions().bias_states.any());
}
