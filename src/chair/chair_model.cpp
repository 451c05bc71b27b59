#include "wheelchair_localization/chair/chair_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "wheelchair_localization/chair/biased_sensor_models.h"
#include "wheelchair_localization/filter/angles.h"

namespace wheelchair_localization
{
namespace chair
{

using filter::Measurement;

namespace
{
constexpr double kNever = -std::numeric_limits<double>::infinity();
// A still chair's gyro reads its bias and noise: a rate further than this many standard deviations
// (of the noise and the bias' own uncertainty) from the bias is motion, not bias.
constexpr double kStillRateGateSigma = 5.0;
// A parked chair's compass is fused as if it had moved this far (m): its samples then barely count.
constexpr double kMinCompassTravel_m = 1e-6;
}  // namespace

ChairModel::ChairModel(const ChairModelOptions& options)
  : options_(options)
  , zero_velocity_(options.zero_velocity_window_s, options.zero_velocity_speed_mps,
                   options.zero_velocity_yaw_rate_radps)
  , yaw_gate_(options.magnetic_disturbance_window_s, options.magnetic_disturbance_threshold,
              options.gyro_noise_density,
              options.compass_local_deviation_std_rad * options.compass_local_deviation_std_rad,
              options.magnetic_disturbance_recovery_s)
  , magnetic_field_(options.magnetic_field)
  , steady_driving_(options.odometry_scale.steady)
  , gps_error_process_(GpsErrorProcessOptions(), options.gps_white_noise_std_m, options.gps_bias_std_m,
                       options.gps_bias_time_constant_s)
  , gps_bias_process_std_m_(options.gps_bias_std_m)
  , bias_states_(biasStateOptions(options).any())
  , first_measurement_time_s_(kNever)
{
  last_stamp_s_.fill(kNever);
  last_arrival_s_.fill(kNever);
  last_ground_speed_time_s_ = kNever;
}

void ChairModel::reset()
{
  *this = ChairModel(options_);
}

void ChairModel::restartClock()
{
  yaw_gate_.restartClock();
  magnetic_field_.restartClock();
  steady_driving_.forget();
  gps_error_process_.restartClock();
  last_ground_speed_time_s_ = kNever;
  zero_velocity_.forget();
  gps_pending_ = false;
  last_compass_time_s_ = -1.0;
  first_measurement_time_s_ = kNever;
  last_stamp_s_.fill(kNever);
  last_arrival_s_.fill(kNever);
}

namespace
{
constexpr int kGyro = 0, kWheels = 1, kGps = 2;
}  // namespace

int ChairModel::reliedOnSensor(const Measurement& measurement) const
{
  if (measurement.sensor_id == options_.imu_sensor_id)
  {
    return findRow(measurement, filter::kVyaw) >= 0 ? kGyro : -1;
  }
  if (measurement.sensor_id == options_.odometry_sensor_id)
  {
    return kWheels;
  }
  return measurement.sensor_id == options_.gps_sensor_id ? kGps : -1;
}

void ChairModel::noteArrival(const Measurement& measurement, double arrival_s)
{
  const int sensor = reliedOnSensor(measurement);
  if (sensor >= 0)
  {
    last_arrival_s_[sensor] = std::max(last_arrival_s_[sensor], arrival_s);
  }
}

void ChairModel::addMagneticField(double time_s, const double field_body[3], double roll_rad, double pitch_rad)
{
  if (options_.magnetic_field_check)
  {
    magnetic_field_.add(time_s, field_body, roll_rad, pitch_rad, !yaw_gate_.disturbed());
    ++magnetic_field_samples_;
  }
}

bool ChairModel::heardWithin(double last_time_s, double now_s, double timeout_s)
{
  return now_s - last_time_s <= timeout_s;  // -inf (never) is never within
}

bool ChairModel::silentAt(double last_time_s, double now_s, double timeout_s) const
{
  if (last_time_s == kNever)
  {
    return first_measurement_time_s_ != kNever && now_s - first_measurement_time_s_ > timeout_s;
  }
  return now_s - last_time_s > timeout_s;
}

bool ChairModel::adjust(const filter::Ekf& predicted, Measurement& measurement)
{
  if (bias_states_ && !predicted.hasBiasStates())
  {
    // The gyro, wheel and GPS models measure the bias states: without them the rates would go uncorrected.
    throw std::logic_error("ChairModel: the filter has no bias states; build it with biasStateOptions()");
  }
  const double time_s = measurement.time_s;
  if (first_measurement_time_s_ == kNever)
  {
    first_measurement_time_s_ = time_s;
  }
  gps_pending_ = false;
  const int sensor = reliedOnSensor(measurement);
  if (sensor == kWheels && !heardWithin(last_stamp_s_[kWheels], time_s, options_.odometry_timeout_s))
  {
    zero_velocity_.forget();  // a gap in the wheels' stamps: what they did in it is unknown
  }
  if (sensor >= 0)
  {
    last_stamp_s_[sensor] = std::max(last_stamp_s_[sensor], time_s);
  }
  zero_velocity_applied_ = false;
  if (measurement.sensor_id == options_.gps_velocity_sensor_id)
  {
    return adjustGroundSpeed(predicted, measurement);
  }
  if (measurement.sensor_id == options_.odometry_sensor_id && findRow(measurement, filter::kVx) >= 0)
  {
    adjustOdometry(predicted, measurement);
  }
  if (measurement.sensor_id == options_.imu_sensor_id)
  {
    adjustAngularVelocity(predicted, measurement);
    if (!adjustOrientation(predicted, measurement))
    {
      return false;
    }
  }
  if (measurement.sensor_id == options_.gps_sensor_id && options_.gps_bias_estimation)
  {
    return adjustGpsBiasState(measurement);
  }
  return measurement.size() > 0;
}

void ChairModel::adjustOdometry(const filter::Ekf& predicted, Measurement& measurement)
{
  const int vx_row = findRow(measurement, filter::kVx);
  const int yaw_rate_row = findRow(measurement, filter::kVyaw);
  if (options_.odometry_scale_estimation)
  {
    steady_driving_.add(measurement.time_s, measurement.values(vx_row), predicted.state()(filter::kYaw));
  }
  if (options_.gps_bias_estimation)
  {
    gps_error_process_.addOdometry(measurement.time_s, measurement.values(vx_row), predicted.state()(filter::kYaw));
  }
  const double yaw_rate = yaw_rate_row >= 0 ? measurement.values(yaw_rate_row) : 0.0;
  if (options_.zero_velocity_updates &&
      zero_velocity_.update(measurement.time_s, measurement.values(vx_row), yaw_rate))
  {
    for (int index : { filter::kVx, filter::kVy, filter::kVz, filter::kVyaw })
    {
      setRow(measurement, index, 0.0, options_.zero_velocity_variance);
    }
    ++zero_velocity_updates_;
    zero_velocity_applied_ = true;
    if (options_.gyro_bias_estimation)
    {
      // Stillness is known only up to the wheels' last message: a chair starting to turn on the spot
      // meanwhile would, pinned still, teach its turn rate as gyro bias, and through the bias' correlation
      // with the heading turn the heading by the bias times the time it was unknown. A chair the filter
      // sees moving (the gyro's rate far outside its noise and the bias' uncertainty) is not pinned.
      measurement.mahalanobis_threshold = std::min(measurement.mahalanobis_threshold, kStillRateGateSigma);
    }
    return;
  }
  if (options_.prefer_gyro_yaw_rate && yaw_rate_row >= 0)
  {
    if (heardWithin(heardAt(kGyro), measurement.time_s, options_.imu_timeout_s))
    {
      removeRow(measurement, yaw_rate_row);
    }
    else
    {
      ++wheel_yaw_rates_for_silent_imu_;  // no gyro: the wheels' yaw rate is the only one there is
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
}

void ChairModel::adjustAngularVelocity(const filter::Ekf& predicted, Measurement& measurement)
{
  // The filter's gyro-rate model subtracts the bias state; the compass window integrates the rates too.
  const int row = findRow(measurement, filter::kVyaw);
  if (row >= 0 && options_.magnetic_disturbance_rejection)
  {
    const double bias = options_.gyro_bias_estimation ? predicted.biasState()(filter::kGyroBiasYaw) : 0.0;
    yaw_gate_.addRate(measurement.time_s, measurement.values(row) - bias);
  }
}

double ChairModel::compassLocalVariance() const
{
  const double deviation_std = std::max(options_.compass_local_deviation_std_rad, options_.compass_std_floor_rad);
  return deviation_std * deviation_std;
}

void ChairModel::initializing(Measurement& measurement)
{
  const int row = measurement.sensor_id == options_.imu_sensor_id ? findRow(measurement, filter::kYaw) : -1;
  if (row < 0)
  {
    return;
  }
  // As adjustOrientation fuses a first sample: one correlation length's deviation, or the floor.
  if (options_.compass_correlation_length_m > 0.0)
  {
    measurement.covariance(row, row) += compassLocalVariance();
  }
  else
  {
    measurement.covariance(row, row) = std::max(measurement.covariance(row, row),
                                                options_.compass_std_floor_rad * options_.compass_std_floor_rad);
  }
}

bool ChairModel::adjustOrientation(const filter::Ekf& predicted, Measurement& measurement)
{
  const int row = findRow(measurement, filter::kYaw);
  if (row < 0)
  {
    return true;
  }
  // The gate judges the compass by its own accuracy, not by the floored and correlation-inflated variance below.
  const double compass_variance = measurement.covariance(row, row);
  const double floor_variance = options_.compass_std_floor_rad * options_.compass_std_floor_rad;
  const bool spatial = options_.compass_correlation_length_m > 0.0;
  if (!spatial && compass_variance < floor_variance)
  {
    measurement.covariance(row, row) = floor_variance;  // a larger diagonal keeps R positive semi-definite
  }
  if (options_.compass_correlation_time_s > 0.0 || spatial)
  {
    const bool first = last_compass_time_s_ < 0.0;
    const double interval_s = first ? 0.0 : measurement.time_s - last_compass_time_s_;
    if (!first && interval_s <= 0.0)
    {
      // Stamped with (or before) the last compass sample: a driver that stamps on arrival gives a burst one
      // stamp. It adds nothing to what that sample said about an error correlated over seconds, and fused
      // uninflated it would make the heading as confident as a burst is long (the heading NEES of the
      // simulated runs reached 19 when bursts were frequent).
      ++compass_repeats_skipped_;
      removeRow(measurement, row);
      return measurement.size() > 0;
    }
    last_compass_time_s_ = measurement.time_s;
    if (interval_s > 0.0 && interval_s < options_.compass_correlation_time_s)
    {
      measurement.covariance(row, row) *= options_.compass_correlation_time_s / interval_s;
    }
    if (spatial)
    {
      const double local_variance = compassLocalVariance();
      const double speed_mps = std::hypot(predicted.state()(filter::kVx), predicted.state()(filter::kVy));
      const double moved_m = first ? options_.compass_correlation_length_m : speed_mps * interval_s;
      const double samples_per_length =
          options_.compass_correlation_length_m / std::max(moved_m, kMinCompassTravel_m);
      measurement.covariance(row, row) += local_variance * std::max(1.0, samples_per_length);
    }
  }
  if (!options_.magnetic_disturbance_rejection)
  {
    return true;
  }
  // The rates the gate integrates are corrected by the learnt bias (its variance) or not at all (the prior's).
  const double rate_bias_variance =
      options_.gyro_bias_estimation ? predicted.biasCovariance()(filter::kGyroBiasYaw, filter::kGyroBiasYaw)
                                    : options_.gyro_bias_initial_std_radps * options_.gyro_bias_initial_std_radps;
  bool accept = yaw_gate_.accept(measurement.time_s, measurement.values(row), compass_variance,
                                 options_.compass_yaw_noise_rad * options_.compass_yaw_noise_rad, rate_bias_variance,
                                 predicted.state()(filter::kYaw), predicted.covariance()(filter::kYaw, filter::kYaw));
  // The field's own magnitude and dip catch what the gyro cannot see (a parked chair's disturbance).
  accept = accept && !(options_.magnetic_field_check && magnetic_field_.disturbed());
  if (accept)
  {
    return true;
  }
  ++yaw_samples_skipped_;
  if (options_.disturbed_yaw_std_rad > 0.0)
  {
    const double floor = options_.disturbed_yaw_std_rad * options_.disturbed_yaw_std_rad;
    setRow(measurement, filter::kYaw, measurement.values(row), std::max(measurement.covariance(row, row), floor));
    return true;
  }
  removeRow(measurement, row);
  return measurement.size() > 0;
}

void ChairModel::afterUpdate(const Measurement& measurement, const filter::UpdateResult& result)
{
  if (gps_pending_ && measurement.sensor_id == options_.gps_sensor_id)
  {
    gps_fixes_gated_by_filter_ += result.outcome == filter::UpdateOutcome::kRejectedByGate ? 1 : 0;
  }
  gps_pending_ = false;
}

ChairModelStatus ChairModel::status(double now_s) const
{
  ChairModelStatus status;
  status.imu_silent = options_.imu_sensor_id >= 0 && silentAt(heardAt(kGyro), now_s, options_.imu_timeout_s);
  status.odometry_silent =
      options_.odometry_sensor_id >= 0 && silentAt(heardAt(kWheels), now_s, options_.odometry_timeout_s);
  status.gps_silent = options_.gps_sensor_id >= 0 && silentAt(heardAt(kGps), now_s, options_.gps_timeout_s);
  status.wheel_yaw_rates_fused_for_silent_imu = wheel_yaw_rates_for_silent_imu_;
  status.stationary = zero_velocity_.stationary() && !status.odometry_silent;
  status.zero_velocity_updates = zero_velocity_updates_;
  for (int axis = 0; axis < 3; ++axis)
  {
    status.gyro_bias_radps[axis] = filter_bias_(filter::kGyroBiasRoll + axis);
    status.gyro_bias_std_radps[axis] = std::sqrt(filter_bias_variance_(filter::kGyroBiasRoll + axis));
  }
  status.compass_disturbed = yaw_gate_.disturbed();
  status.compass_disturbances = yaw_gate_.disturbances();
  status.magnetic_field_disturbed = magnetic_field_.disturbed();
  status.magnetic_field_disturbances = magnetic_field_.disturbances();
  status.magnetic_field_samples = magnetic_field_samples_;
  status.yaw_samples_skipped = yaw_samples_skipped_;
  status.compass_repeats_skipped = compass_repeats_skipped_;
  status.gyro_gaps = yaw_gate_.rateGaps();
  for (int axis = 0; axis < 2; ++axis)
  {
    status.gps_bias_m[axis] = filter_bias_(filter::kGpsBiasX + axis);
    status.gps_bias_std_m[axis] = std::sqrt(filter_bias_variance_(filter::kGpsBiasX + axis));
  }
  status.gps_fixes_gated = gps_fixes_gated_by_filter_;
  status.gps_fixes_restated = gps_fixes_restated_;
  status.odometry_restated = odometry_restated_;
  status.imu_restated = imu_restated_;
  status.odometry_scale = 1.0 + filter_bias_(filter::kOdometryScale);
  status.odometry_scale_std = std::sqrt(filter_bias_variance_(filter::kOdometryScale));
  status.odometry_yaw_rate_scale = 1.0 + filter_bias_(filter::kOdometryYawRateScale);
  status.ground_speeds_fused = ground_speeds_fused_;
  status.doppler_std_mps = std::sqrt(ground_speed_variance_);
  if (options_.gps_bias_estimation)
  {
    status.gps_bias_process_std_m = gps_bias_process_std_m_;
  }
  return status;
}

}  // namespace chair
}  // namespace wheelchair_localization
