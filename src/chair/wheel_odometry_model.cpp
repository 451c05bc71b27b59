#include "wheelchair_localization/chair/wheel_odometry_model.h"

#include <algorithm>

#include "wheelchair_localization/chair/measurement_rows.h"

namespace wheelchair_localization
{
namespace chair
{

using filter::Measurement;

WheelOdometryModel::WheelOdometryModel(const WheelOdometryOptions& options)
  : options_(options)
  , zero_velocity_(options.zero_velocity_window_s, options.zero_velocity_speed_mps,
                   options.zero_velocity_yaw_rate_radps)
{}

bool WheelOdometryModel::adjust(Measurement& measurement, bool gyro_heard, double still_gate_sigma)
{
  const int vx_row = findRow(measurement, filter::kVx);
  const int yaw_rate_row = findRow(measurement, filter::kVyaw);
  const double yaw_rate = yaw_rate_row >= 0 ? measurement.values(yaw_rate_row) : 0.0;
  if (options_.zero_velocity_updates && zero_velocity_.update(measurement.time_s, measurement.values(vx_row), yaw_rate))
  {
    for (int index : { filter::kVx, filter::kVy, filter::kVz, filter::kVyaw })
    {
      setRow(measurement, index, 0.0, options_.zero_velocity_variance);
    }
    ++zero_velocity_updates_;
    measurement.mahalanobis_threshold = std::min(measurement.mahalanobis_threshold, still_gate_sigma);
    return true;
  }
  if (options_.prefer_gyro_yaw_rate && yaw_rate_row >= 0)
  {
    if (gyro_heard)
    {
      removeRow(measurement, yaw_rate_row);
    }
    else
    {
      ++wheel_yaw_rates_for_silent_gyro_;  // no gyro: the wheels' yaw rate is the only one there is
    }
  }
  if (options_.diff_drive_constraint)
  {
    // Unless the user measures them, the sideways and vertical speeds of a chair on its wheels are zero.
    for (int index : { filter::kVy, filter::kVz })
    {
      if (findRow(measurement, index) < 0)
      {
        setRow(measurement, index, 0.0, options_.lateral_velocity_variance);
      }
    }
  }
  return false;
}

}  // namespace chair
}  // namespace wheelchair_localization
