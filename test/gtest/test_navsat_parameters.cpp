// navsat_transform_node's parameters without a master: robot_localization's defaults, each value read,
// bad values and ranges refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>

#include "parameter_test_support.h"
#include "wheelchair_localization/ros/navsat_parameters.h"
#include "wheelchair_localization/ros/yaml_parameters.h"

namespace wl = wheelchair_localization::ros_interface;

namespace
{
wl::NavSatParameters load(const std::string& yaml)
{
  return wl::loadNavSatParameters(wl::TreeParameterSource(wl::parseYamlParameters(yaml)));
}

std::string refused(const std::string& yaml)
{
  return wheelchair_localization::parameter_test::refusedParameter([&] { load(yaml); });
}
}  // namespace

TEST(NavSatParametersWithoutMaster, DefaultsAreRobotLocalizations)
{
  const wl::NavSatParameters p = load("");
  EXPECT_DOUBLE_EQ(p.frequency_hz, 10.0);
  EXPECT_DOUBLE_EQ(p.delay_s, 0.0);
  EXPECT_DOUBLE_EQ(p.magnetic_declination_rad, 0.0);
  EXPECT_DOUBLE_EQ(p.yaw_offset_rad, 0.0);
  EXPECT_FALSE(p.zero_altitude);
  EXPECT_FALSE(p.broadcast_utm_transform);
  EXPECT_FALSE(p.use_odometry_yaw);
  EXPECT_FALSE(p.wait_for_datum);
  EXPECT_FALSE(p.has_datum);
  EXPECT_EQ(p.utm_frame, "utm");
  EXPECT_EQ(p.event_loop, wl::EventLoop::kNetworkThread);
}

TEST(NavSatParametersWithoutMaster, EveryValueIsRead)
{
  const wl::NavSatParameters p = load(
      "frequency: 5\ndelay: 2.5\nmagnetic_declination_radians: 0.1\nyaw_offset: 1.5707963\n"
      "zero_altitude: true\nbroadcast_utm_transform: true\nbroadcast_utm_transform_as_parent_frame: true\n"
      "publish_filtered_gps: true\nuse_odometry_yaw: true\nwait_for_datum: true\ntransform_timeout: 0.5\n"
      "utm_frame: earth_utm\nevent_loop: roscpp\ndatum: [55.944, -3.187, 0.5]\n");
  EXPECT_DOUBLE_EQ(p.frequency_hz, 5.0);
  EXPECT_DOUBLE_EQ(p.delay_s, 2.5);
  EXPECT_DOUBLE_EQ(p.magnetic_declination_rad, 0.1);
  EXPECT_NEAR(p.yaw_offset_rad, M_PI / 2.0, 1e-7);
  EXPECT_TRUE(p.zero_altitude && p.broadcast_utm_transform && p.broadcast_utm_transform_as_parent_frame);
  EXPECT_TRUE(p.publish_filtered_gps && p.use_odometry_yaw && p.wait_for_datum);
  EXPECT_DOUBLE_EQ(p.transform_timeout_s, 0.5);
  EXPECT_EQ(p.utm_frame, "earth_utm");
  EXPECT_EQ(p.event_loop, wl::EventLoop::kRoscpp);
  ASSERT_TRUE(p.has_datum);
  EXPECT_DOUBLE_EQ(p.datum_latitude_deg, 55.944);
  EXPECT_DOUBLE_EQ(p.datum_longitude_deg, -3.187);
  EXPECT_DOUBLE_EQ(p.datum_yaw_rad, 0.5);
}

TEST(NavSatParametersWithoutMaster, BadValuesAndRangesNameTheParameter)
{
  // (parameter, a value it refuses): below or above its range, of the wrong type, not one of its choices.
  const std::pair<std::string, std::string> bad[] = {
    { "frequency", "0" },
    { "frequency", "2000" },
    { "delay", "-1" },
    { "magnetic_declination_radians", "4" },
    { "yaw_offset", "7" },
    { "zero_altitude", "2" },
    { "transform_timeout", "-0.1" },
    { "utm_frame", "3" },
    { "event_loop", "spinner" },
    { "datum", "[95.0, 0.0, 0.0]" },
    { "datum", "[0.0, 190.0, 0.0]" },
    { "datum", "[55.9, -3.2]" },
  };
  for (const auto& entry : bad)
  {
    EXPECT_EQ(refused(entry.first + ": " + entry.second), entry.first) << entry.second;
  }
  EXPECT_EQ(refused(""), "");
}
