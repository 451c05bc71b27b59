#include "wheelchair_localization/ros/navsat_parameters.h"

#include <cmath>
#include <limits>
#include <vector>

#include "wheelchair_localization/ros/parameter_reading.h"

namespace wheelchair_localization
{
namespace ros_interface
{

NavSatParameters loadNavSatParameters(const ParameterSource& source)
{
  const double inf = std::numeric_limits<double>::infinity();
  NavSatParameters p;
  p.frequency_hz = readDouble(source, "frequency", p.frequency_hz, 1e-3, 1000.0);
  p.delay_s = readDouble(source, "delay", p.delay_s, 0.0, 3600.0);
  p.magnetic_declination_rad =
      readDouble(source, "magnetic_declination_radians", p.magnetic_declination_rad, -M_PI, M_PI);
  p.yaw_offset_rad = readDouble(source, "yaw_offset", p.yaw_offset_rad, -2.0 * M_PI, 2.0 * M_PI);
  p.zero_altitude = readBool(source, "zero_altitude", p.zero_altitude);
  p.broadcast_utm_transform = readBool(source, "broadcast_utm_transform", p.broadcast_utm_transform);
  p.broadcast_utm_transform_as_parent_frame =
      readBool(source, "broadcast_utm_transform_as_parent_frame", p.broadcast_utm_transform_as_parent_frame);
  p.publish_filtered_gps = readBool(source, "publish_filtered_gps", p.publish_filtered_gps);
  p.use_odometry_yaw = readBool(source, "use_odometry_yaw", p.use_odometry_yaw);
  p.wait_for_datum = readBool(source, "wait_for_datum", p.wait_for_datum);
  p.transform_timeout_s = readDouble(source, "transform_timeout", p.transform_timeout_s, 0.0, inf);
  p.utm_frame = readString(source, "utm_frame", p.utm_frame);
  p.event_loop = readEventLoop(source, "event_loop", p.event_loop);
  if (source.has("datum"))
  {
    const std::vector<double> datum = readDoubleList(source, "datum");
    if (datum.size() != 3 || std::abs(datum[0]) > 90.0 || std::abs(datum[1]) > 180.0 || !std::isfinite(datum[2]))
    {
      throw ParameterError("datum", "must be [latitude_deg in [-90, 90], longitude_deg in [-180, 180], yaw_rad]");
    }
    p.has_datum = true;
    p.datum_latitude_deg = datum[0];
    p.datum_longitude_deg = datum[1];
    p.datum_yaw_rad = datum[2];
  }
  return p;
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
