// navsat_transform_node's parameters, robot_localization's names, read and
// validated in one place.
#ifndef WHEELCHAIR_LOCALIZATION_ROS_NAVSAT_PARAMETERS_H
#define WHEELCHAIR_LOCALIZATION_ROS_NAVSAT_PARAMETERS_H

#include <string>

#include "wheelchair_localization/ros/cycle_loop.h"
#include "wheelchair_localization/ros/parameter_source.h"

namespace wheelchair_localization
{
namespace ros_interface
{

struct NavSatParameters
{
  double frequency_hz = 10.0;
  double delay_s = 0.0;
  double magnetic_declination_rad = 0.0;
  double yaw_offset_rad = 0.0;
  bool zero_altitude = false;
  bool broadcast_utm_transform = false;
  bool broadcast_utm_transform_as_parent_frame = false;
  bool publish_filtered_gps = false;
  bool use_odometry_yaw = false;
  bool wait_for_datum = false;
  bool has_datum = false;  // `datum` given: [latitude_deg, longitude_deg, yaw_rad]
  double datum_latitude_deg = 0.0;
  double datum_longitude_deg = 0.0;
  double datum_yaw_rad = 0.0;
  double transform_timeout_s = 0.0;
  std::string utm_frame = "utm";
  EventLoop event_loop = EventLoop::kNetworkThread;  // how the node runs (cycle_loop.h)
};

// Throws ParameterError naming the parameter and the accepted range.
NavSatParameters loadNavSatParameters(const ParameterSource& source);

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_NAVSAT_PARAMETERS_H
