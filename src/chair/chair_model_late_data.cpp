// The wheelchair model's handling of measurements that reach the filter after it has moved past their
// stamp: restated at the filter's time where a chair's motion in the lag is known well enough.
#include "wheelchair_localization/chair/chair_model.h"

#include "wheelchair_localization/filter/angles.h"

namespace wheelchair_localization
{
namespace chair
{

using filter::Measurement;

bool ChairModel::bringForward(const filter::Ekf& filter, Measurement& measurement, double state_time_s)
{
  if (measurement.sensor_id == options_.odometry_sensor_id)
  {
    return bringOdometryForward(measurement, state_time_s);
  }
  if (measurement.sensor_id == options_.imu_sensor_id)
  {
    return bringImuForward(filter, measurement, state_time_s);
  }
  if (measurement.sensor_id != options_.gps_sensor_id || !options_.gps.gps_bias_estimation)
  {
    return false;
  }
  gps_.bringForward(filter, measurement, state_time_s - measurement.time_s);
  return true;
}

bool ChairModel::bringImuForward(const filter::Ekf& filter, Measurement& measurement, double state_time_s)
{
  const double lag_s = state_time_s - measurement.time_s;
  if (lag_s > options_.imu_latency_limit_s)
  {
    return false;
  }
  // Rates and accelerations barely change in the lag; the heading has turned by the filter's yaw rate.
  const int yaw_row = findRow(measurement, filter::kYaw);
  if (yaw_row >= 0)
  {
    measurement.values(yaw_row) =
        filter::wrapAngle(measurement.values(yaw_row) + filter.state()(filter::kVyaw) * lag_s);
  }
  ++imu_restated_;
  return true;
}

bool ChairModel::bringOdometryForward(const Measurement& measurement, double state_time_s)
{
  if (state_time_s - measurement.time_s > options_.odometry_latency_limit_s)
  {
    return false;
  }
  for (int row = 0; row < measurement.size(); ++row)
  {
    if (measurement.state_indices[row] < filter::kVx || measurement.state_indices[row] > filter::kVyaw)
    {
      return false;  // a pose (a differential or absolute odometry input) would need moving, not restating
    }
  }
  ++odometry_restated_;
  return true;
}

}  // namespace chair
}  // namespace wheelchair_localization
