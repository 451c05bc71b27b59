// The wheelchair model's side of the filter's bias states: which
// states, and the sensors' measurement models and gates that use them.
#include "wheelchair_localization/chair/chair_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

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
  if (options.gyro_bias_estimation)
  {
    for (int axis = 0; axis < 3; ++axis)
    {
      enableRandomWalk(states.models[filter::kGyroBiasRoll + axis], options.gyro_bias_initial_std_radps,
                       options.gyro_bias_random_walk);
    }
  }
  if (options.odometry_scale_estimation)
  {
    enableRandomWalk(states.models[filter::kOdometryScale], options.odometry_scale.initial_std,
                     options.odometry_scale.random_walk_per_sqrt_s);
    enableRandomWalk(states.models[filter::kOdometryYawRateScale], options.odometry_yaw_rate_scale_initial_std,
                     options.odometry_scale.random_walk_per_sqrt_s);
  }
  if (options.gps_bias_estimation)
  {
    for (int axis = 0; axis < 2; ++axis)
    {
      filter::BiasStateModel& model = states.models[filter::kGpsBiasX + axis];
      model.enabled = true;
      model.initial_std = options.gps_bias_std_m;
      model.time_constant_s = options.gps_bias_time_constant_s;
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
  if (measurement.sensor_id == options_.imu_sensor_id && options_.gyro_bias_estimation)
  {
    linearizeGyroRates(predicted, measurement, jacobian);
  }
  else if (measurement.sensor_id == options_.odometry_sensor_id && options_.odometry_scale_estimation &&
           !zero_velocity_applied_)
  {
    linearizeWheelOdometry(predicted, measurement, true, jacobian);
  }
  else if (measurement.sensor_id == options_.gps_sensor_id && options_.gps_bias_estimation)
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
  if (!options_.gps_bias_estimation)
  {
    return false;
  }
  const double std_m = gps_bias_process_std_m_;
  bool changed = false;
  for (int index : { filter::kGpsBiasX, filter::kGpsBiasY })
  {
    filter::BiasStateModel& model = process.models[index];
    if (std::abs(model.initial_std - std_m) > 1e-3 * std_m)
    {
      model.initial_std = std_m;
      changed = true;
    }
  }
  return changed;
}

bool ChairModel::adjustGpsBiasState(Measurement& measurement)
{
  // The filter's bias states take the slowly wandering part of the fix's error: the fix is fused with
  // the white rest of its reported variance, and a jump beyond the gate (multipath) is not fused.
  const int x_row = findRow(measurement, filter::kX), y_row = findRow(measurement, filter::kY);
  if (x_row >= 0 && y_row >= 0)
  {
    gps_error_process_.addFix(measurement.time_s, measurement.values(x_row), measurement.values(y_row));
    // The learnt wander rate 2 sigma^2 / tau as a larger sigma at the configured tau: a receiver that
    // wanders faster than configured is trusted less over minutes too, never more.
    gps_bias_process_std_m_ =
        std::sqrt(0.5 * gps_error_process_.wanderRate() * options_.gps_bias_time_constant_s);
  }
  for (int axis = 0; axis < 2; ++axis)
  {
    const int row = findRow(measurement, filter::kX + axis);
    if (row >= 0)
    {
      setRow(measurement, filter::kX + axis, measurement.values(row),
             gpsWhiteVariance(measurement.covariance(row, row), options_.gps_bias_std_m));
    }
  }
  measurement.mahalanobis_threshold = std::min(measurement.mahalanobis_threshold, options_.gps_innovation_gate_sigma);
  gps_pending_ = true;
  return measurement.size() > 0;
}

namespace
{
// A SiRF receiver's static navigation reports a speed of exactly zero: NMEA's resolution (0.01 knot) is
// below this. Only that is dropped; a threshold on the noisy speed itself would cut off its low tail and
// read the chair fast (3% at 0.3 m/s of noise, a walking pace and a 0.5 m/s cut).
constexpr double kStaticNavigationZeroMps = 0.01;
}  // namespace

bool ChairModel::adjustGroundSpeed(const filter::Ekf& predicted, Measurement& measurement)
{
  const int east_row = findRow(measurement, filter::kVx), north_row = findRow(measurement, filter::kVy);
  if (!options_.odometry_scale_estimation || east_row < 0 || north_row < 0)
  {
    return false;
  }
  // A receiver's velocity is compared with the chair's only while it drives steadily straight: below a
  // walking pace a SiRF receiver's static navigation holds or zeroes it, and accelerating or turning
  // the receiver's latency and the antenna's lever arm would enter. Each epoch is reported twice (RMC
  // and VTG).
  if (measurement.time_s - last_ground_speed_time_s_ < options_.odometry_scale.min_speed_interval_s ||
      steady_driving_.steadySpeed(measurement.time_s) < 0.0)
  {
    return false;
  }
  last_ground_speed_time_s_ = measurement.time_s;
  // The receiver's ENU velocity along the chair's heading: linear in the receiver's noise, so unbiased
  // (the magnitude is not: noise across the track lengthens it by about variance / (2 speed): 2% at 0.3 m/s
  // of noise per axis and a walking pace, as much as the scale error it is to measure). Straight ahead
  // its sensitivity to the heading's error is the speed across the track, nil.
  const double yaw = predicted.state()(filter::kYaw);
  const double east = measurement.values(east_row), north = measurement.values(north_row);
  const double along_mps = east * std::cos(yaw) + north * std::sin(yaw);
  if (std::hypot(east, north) < kStaticNavigationZeroMps)
  {
    return false;  // static navigation's zero while the wheels say the chair drives
  }
  doppler_noise_.addCrossTrack(north * std::cos(yaw) - east * std::sin(yaw));
  const double variance = doppler_noise_.variance(
      0.5 * (measurement.covariance(east_row, east_row) + measurement.covariance(north_row, north_row)));
  Measurement ground_speed = measurement;
  ground_speed.values.resize(1);
  ground_speed.covariance.resize(1, 1);
  ground_speed.state_indices[0] = filter::kVx;
  ground_speed.values(0) = along_mps;
  ground_speed.covariance(0, 0) = variance;
  ground_speed_variance_ = variance;
  ground_speed.mahalanobis_threshold = std::min(measurement.mahalanobis_threshold,
                                                std::sqrt(options_.odometry_scale.speed_gate_chi_square));
  measurement = ground_speed;
  ++ground_speeds_fused_;
  return true;
}

}  // namespace chair
}  // namespace wheelchair_localization
