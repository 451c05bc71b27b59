#include "wheelchair_localization/chair/chair_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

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
constexpr int kGyro = 0, kWheels = 1, kGps = 2;
// How long after the wheels last said the chair is still its gyro rates are held (s): five 50 Hz frames.
constexpr double kStillGyroHoldS = 0.1;
}  // namespace

ChairModel::ChairModel(const ChairModelOptions& options)
  : options_(options)
  , bias_states_(biasStateOptions(options).any())
  , wheels_(options.wheels)
  , compass_(options.compass)
  , gps_(options.gps)
  , ground_speed_(options.odometry_scale)
  , first_measurement_time_s_(kNever)
{
  last_stamp_s_.fill(kNever);
  last_arrival_s_.fill(kNever);
}

void ChairModel::reset()
{
  *this = ChairModel(options_);
}

void ChairModel::restartClock()
{
  wheels_.restartClock();
  compass_.restartClock();
  gps_.restartClock();
  ground_speed_.restartClock();
  still_gyro_.endStop();
  first_measurement_time_s_ = kNever;
  last_stamp_s_.fill(kNever);
  last_arrival_s_.fill(kNever);
}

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
  compass_.addMagneticField(time_s, field_body, roll_rad, pitch_rad);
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
  const int sensor = reliedOnSensor(measurement);
  if (sensor == kWheels && !heardWithin(last_stamp_s_[kWheels], time_s, options_.odometry_timeout_s))
  {
    wheels_.restartClock();  // a gap in the wheels' stamps: what they did in it is unknown
  }
  if (sensor >= 0)
  {
    last_stamp_s_[sensor] = std::max(last_stamp_s_[sensor], time_s);
  }
  zero_velocity_applied_ = false;
  if (measurement.sensor_id == options_.gps_velocity_sensor_id)
  {
    return options_.odometry_scale.odometry_scale_estimation && ground_speed_.adjust(predicted, measurement);
  }
  if (measurement.sensor_id == options_.odometry_sensor_id && findRow(measurement, filter::kVx) >= 0)
  {
    adjustOdometry(predicted, measurement);
  }
  if (measurement.sensor_id == options_.imu_sensor_id)
  {
    // The filter's gyro-rate model subtracts the bias state; the compass window integrates the rates too.
    const int rate_row = findRow(measurement, filter::kVyaw);
    if (rate_row >= 0)
    {
      const double bias = options_.gyro_bias.gyro_bias_estimation ? predicted.biasState()(filter::kGyroBiasYaw) : 0.0;
      compass_.addRate(time_s, measurement.values(rate_row) - bias);
      if (holdsStillGyro(predicted, time_s, measurement.values(rate_row), measurement.covariance(rate_row, rate_row)))
      {
        still_gyro_.add(measurement.values(rate_row), measurement.covariance(rate_row, rate_row));
        removeRow(measurement, rate_row);
      }
    }
    const int yaw_row = findRow(measurement, filter::kYaw);
    if (yaw_row >= 0)
    {
      // The rates the compass is judged by are corrected by the learnt bias (its variance) or not at all
      // (the prior's).
      const double prior_std = options_.gyro_bias.gyro_bias_initial_std_radps;
      const double rate_bias_variance = options_.gyro_bias.gyro_bias_estimation
                                            ? predicted.biasCovariance()(filter::kGyroBiasYaw, filter::kGyroBiasYaw)
                                            : prior_std * prior_std;
      if (!compass_.adjust(predicted, measurement, yaw_row, rate_bias_variance))
      {
        return false;
      }
    }
  }
  if (measurement.sensor_id == options_.gps_sensor_id && options_.gps.gps_bias_estimation)
  {
    return gps_.adjust(measurement);
  }
  return measurement.size() > 0;
}

void ChairModel::adjustOdometry(const filter::Ekf& predicted, Measurement& measurement)
{
  const double speed_mps = measurement.values(findRow(measurement, filter::kVx));
  const double yaw_rad = predicted.state()(filter::kYaw);
  if (options_.odometry_scale.odometry_scale_estimation)
  {
    ground_speed_.addOdometry(measurement.time_s, speed_mps, yaw_rad);
  }
  if (options_.gps.gps_bias_estimation)
  {
    gps_.addOdometry(measurement.time_s, speed_mps, yaw_rad);
  }
  // Stillness is known only up to the wheels' last message: a chair starting to turn on the spot
  // meanwhile would, pinned still, teach its turn rate as gyro bias, and through the bias' correlation
  // with the heading turn the heading by the bias times the time it was unknown. A chair the filter
  // sees moving (the gyro's rate far outside its noise and the bias' uncertainty) is not pinned.
  const double still_gate_sigma =
      options_.gyro_bias.gyro_bias_estimation ? kStillRateGateSigma : std::numeric_limits<double>::infinity();
  const bool gyro_heard = heardWithin(heardAt(kGyro), measurement.time_s, options_.imu_timeout_s);
  zero_velocity_applied_ = wheels_.adjust(measurement, gyro_heard, still_gate_sigma);
  still_gyro_row_ = -1;
  if (!wheels_.stationary())
  {
    still_gyro_.endStop();
    gyro_saw_motion_ = false;
  }
  else if (zero_velocity_applied_ && still_gyro_.ready())
  {
    // The held rates measure rate + bias, the rate pinned to zero by the rows above.
    still_gyro_row_ = appendRow(measurement, filter::kVyaw, still_gyro_.mean(), still_gyro_.meanVariance());
    still_gyro_.take();
  }
}

bool ChairModel::holdsStillGyro(const filter::Ekf& predicted, double time_s, double rate_radps,
                                double reported_variance)
{
  // Held only while the wheels' last word is recent: a chair that starts to turn on the spot after it
  // is unseen until they speak again, and its heading meanwhile follows the held rate of zero. Within
  // kStillGyroHoldS that is at most 1/2 * 1 rad/s^2 * (0.1 s)^2 = 0.005 rad at the chair's largest yaw
  // acceleration.
  if (!(options_.gyro_bias.gyro_bias_estimation && options_.gyro_bias.still_gyro_averaging &&
        wheels_.options().zero_velocity_updates && wheels_.stationary() &&
        heardWithin(last_stamp_s_[kWheels], time_s, kStillGyroHoldS)))
  {
    return false;
  }
  // Nor once the gyro has seen a turn the wheels have not yet reported (a slow encoder board): from then
  // to the wheels' first word of motion its rates are fused, the turn followed.
  const double noise_variance = std::max(reported_variance, still_gyro_.sampleVariance());
  const double bias_variance = predicted.biasCovariance()(filter::kGyroBiasYaw, filter::kGyroBiasYaw);
  const double deviation = rate_radps - predicted.biasState()(filter::kGyroBiasYaw);
  if (deviation * deviation > kStillRateGateSigma * kStillRateGateSigma * (noise_variance + bias_variance))
  {
    gyro_saw_motion_ = true;
    still_gyro_.endStop();
  }
  return !gyro_saw_motion_;
}

void ChairModel::initializing(Measurement& measurement)
{
  const int row = measurement.sensor_id == options_.imu_sensor_id ? findRow(measurement, filter::kYaw) : -1;
  if (row >= 0)
  {
    compass_.initializing(measurement, row);
  }
}

void ChairModel::afterUpdate(const Measurement& measurement, const filter::UpdateResult& result)
{
  if (measurement.sensor_id == options_.gps_sensor_id && options_.gps.gps_bias_estimation)
  {
    gps_.afterUpdate(result);
  }
}

ChairModelStatus ChairModel::status(double now_s) const
{
  ChairModelStatus status;
  status.imu_silent = options_.imu_sensor_id >= 0 && silentAt(heardAt(kGyro), now_s, options_.imu_timeout_s);
  status.odometry_silent =
      options_.odometry_sensor_id >= 0 && silentAt(heardAt(kWheels), now_s, options_.odometry_timeout_s);
  status.gps_silent = options_.gps_sensor_id >= 0 && silentAt(heardAt(kGps), now_s, options_.gps_timeout_s);
  status.wheel_yaw_rates_fused_for_silent_imu = wheels_.wheelYawRatesForSilentGyro();
  status.stationary = wheels_.stationary() && !status.odometry_silent;
  status.zero_velocity_updates = wheels_.zeroVelocityUpdates();
  status.still_gyro_samples_averaged = still_gyro_.samplesAveraged();
  status.still_gyro_samples_dropped = still_gyro_.samplesDropped();
  status.still_gyro_noise_std_radps = std::sqrt(still_gyro_.sampleVariance());
  for (int axis = 0; axis < 3; ++axis)
  {
    status.gyro_bias_radps[axis] = filter_bias_(filter::kGyroBiasRoll + axis);
    status.gyro_bias_std_radps[axis] = std::sqrt(filter_bias_variance_(filter::kGyroBiasRoll + axis));
  }
  status.compass_disturbed = compass_.disturbed();
  status.compass_disturbances = compass_.disturbances();
  status.magnetic_field_disturbed = compass_.fieldDisturbed();
  status.magnetic_field_disturbances = compass_.fieldDisturbances();
  status.magnetic_field_samples = compass_.fieldSamples();
  status.yaw_samples_skipped = compass_.samplesSkipped();
  status.compass_repeats_skipped = compass_.repeatsSkipped();
  status.gyro_gaps = compass_.rateGaps();
  for (int axis = 0; axis < 2; ++axis)
  {
    status.gps_bias_m[axis] = filter_bias_(filter::kGpsBiasX + axis);
    status.gps_bias_std_m[axis] = std::sqrt(filter_bias_variance_(filter::kGpsBiasX + axis));
  }
  status.gps_fixes_gated = gps_.gated();
  status.gps_fixes_held_as_jumps = gps_.heldAsJumps();
  status.gps_fixes_restated = gps_.restated();
  status.odometry_restated = odometry_restated_;
  status.imu_restated = imu_restated_;
  status.odometry_scale = 1.0 + filter_bias_(filter::kOdometryScale);
  status.odometry_scale_std = std::sqrt(filter_bias_variance_(filter::kOdometryScale));
  status.odometry_yaw_rate_scale = 1.0 + filter_bias_(filter::kOdometryYawRateScale);
  if (options_.compass.compass_offset_std_rad > 0.0)
  {
    status.compass_offset_rad = filter_bias_(filter::kCompassOffset);
    status.compass_offset_std_rad = std::sqrt(filter_bias_variance_(filter::kCompassOffset));
  }
  status.ground_speeds_fused = ground_speed_.fused();
  status.doppler_std_mps = std::sqrt(ground_speed_.lastVariance());
  if (options_.gps.gps_bias_estimation)
  {
    status.gps_bias_process_std_m = gps_.processStd();
  }
  return status;
}

}  // namespace chair
}  // namespace wheelchair_localization
