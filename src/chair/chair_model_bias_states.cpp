// The wheelchair model's side of the filter's bias states: which states, and which sensor's measurement
// model (biased_sensor_models.h) each measurement is linearised with.
#include "wheelchair_localization/chair/chair_model.h"

#include "wheelchair_localization/chair/biased_sensor_models.h"

namespace wheelchair_localization
{
namespace chair
{

using filter::Measurement;

namespace
{
void enableRandomWalk(filter::BiasStateModel& model, double initial_std, double random_walk)
{
  model.enabled = true;
  model.initial_std = initial_std;
  model.random_walk = random_walk;
}
}  // namespace

filter::BiasStateOptions biasStateOptions(const ChairModelOptions& options)
{
  filter::BiasStateOptions states;
  const GyroBiasOptions& gyro = options.gyro_bias;
  if (gyro.gyro_bias_estimation)
  {
    for (int axis = 0; axis < 3; ++axis)
    {
      enableRandomWalk(states.models[filter::kGyroBiasRoll + axis], gyro.gyro_bias_initial_std_radps,
                       gyro.gyro_bias_random_walk);
    }
  }
  const OdometryScaleOptions& scale = options.odometry_scale;
  if (scale.odometry_scale_estimation)
  {
    enableRandomWalk(states.models[filter::kOdometryScale], scale.initial_std, scale.random_walk_per_sqrt_s);
    enableRandomWalk(states.models[filter::kOdometryYawRateScale], scale.odometry_yaw_rate_scale_initial_std,
                     scale.random_walk_per_sqrt_s);
  }
  if (options.compass.compass_offset_std_rad > 0.0)
  {
    enableRandomWalk(states.models[filter::kCompassOffset], options.compass.compass_offset_std_rad, 0.0);
  }
  if (options.gps.gps_bias_estimation)
  {
    for (int axis = 0; axis < 2; ++axis)
    {
      filter::BiasStateModel& model = states.models[filter::kGpsBiasX + axis];
      model.enabled = true;
      const GpsBiasProcess process = gpsBiasProcess(options.gps, options.gps.gps_bias_std_m);
      model.initial_std = process.std_m;
      model.time_constant_s = process.time_constant_s;
    }
  }
  return states;
}

bool ChairModel::linearize(const filter::Ekf& predicted, const Measurement& measurement,
                           filter::MeasurementJacobian& jacobian)
{
  if (!bias_states_)
  {
    return false;
  }
  filter_bias_ = predicted.biasState();
  filter_bias_variance_ = predicted.biasCovariance().diagonal();
  jacobian = filter::MeasurementJacobian::selection(predicted.state(), measurement);
  if (measurement.sensor_id == options_.imu_sensor_id && options_.gyro_bias.gyro_bias_estimation)
  {
    linearizeGyroRates(predicted, measurement, jacobian);
  }
  if (measurement.sensor_id == options_.imu_sensor_id && options_.compass.compass_offset_std_rad > 0.0)
  {
    linearizeCompassYaw(predicted, measurement, jacobian);
  }
  else if (measurement.sensor_id == options_.odometry_sensor_id && options_.odometry_scale.odometry_scale_estimation &&
           !zero_velocity_applied_)
  {
    linearizeWheelOdometry(predicted, measurement, true, jacobian);
  }
  else if (measurement.sensor_id == options_.odometry_sensor_id && options_.odometry_scale.odometry_scale_estimation &&
           zero_velocity_applied_)
  {
    // A still chair's speed is (1 + s) 0 = 0 whatever the scale: the zero velocity says nothing of it.
    // Left free, the scale would take the filter's speed still lagging the stop for a scale error, the
    // same way at every stop (a scale learnt from the number of stops).
    jacobian.freezeBias(filter::kOdometryScale);
    jacobian.freezeBias(filter::kOdometryYawRateScale);
  }
  if (measurement.sensor_id == options_.odometry_sensor_id && zero_velocity_applied_ &&
      options_.gyro_bias.gyro_bias_estimation && options_.gyro_bias.still_gyro_averaging)
  {
    // The bias is learnt from the averages alone. Without one, the zero rate would teach it the last
    // gyro sample fused before the stop (through the rate's cross-covariance with the bias), at the
    // noise the driver reports.
    if (still_gyro_row_ >= 0)
    {
      linearizeStillGyroAverage(predicted, still_gyro_row_, jacobian);
    }
    else
    {
      jacobian.freezeBias(filter::kGyroBiasYaw);
    }
  }
  if (measurement.sensor_id == options_.gps_sensor_id && options_.gps.gps_bias_estimation)
  {
    linearizeGpsFix(predicted, measurement, jacobian);
  }
  else if (measurement.sensor_id == options_.gps_velocity_sensor_id)
  {
    linearizeGroundSpeed(predicted, measurement, jacobian);
  }
  return true;
}

bool ChairModel::learnedBiasProcess(filter::BiasStateOptions& process)
{
  return options_.gps.gps_bias_estimation && gps_.learnedProcess(process);
}

}  // namespace chair
}  // namespace wheelchair_localization
