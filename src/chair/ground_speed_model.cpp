#include "wheelchair_localization/chair/ground_speed_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "wheelchair_localization/chair/measurement_rows.h"

namespace wheelchair_localization
{
namespace chair
{

using filter::Measurement;

namespace
{
constexpr double kNever = -std::numeric_limits<double>::infinity();
// A SiRF receiver's static navigation reports a speed of exactly zero: NMEA's resolution (0.01 knot) is
// below this. Only that is dropped; a threshold on the noisy speed itself would cut off its low tail and
// read the chair fast (3% at 0.3 m/s of noise, a walking pace and a 0.5 m/s cut).
constexpr double kStaticNavigationZeroMps = 0.01;
}  // namespace

GroundSpeedModel::GroundSpeedModel(const OdometryScaleOptions& options)
  : options_(options)
  , steady_driving_(options.steady)
  , last_time_s_(kNever)
{}

void GroundSpeedModel::restartClock()
{
  steady_driving_.forget();
  last_time_s_ = kNever;
}

void GroundSpeedModel::addOdometry(double time_s, double forward_speed_mps, double yaw_rad)
{
  steady_driving_.add(time_s, forward_speed_mps, yaw_rad);
}

bool GroundSpeedModel::adjust(const filter::Ekf& predicted, Measurement& measurement)
{
  const int east_row = findRow(measurement, filter::kVx), north_row = findRow(measurement, filter::kVy);
  if (east_row < 0 || north_row < 0)
  {
    return false;
  }
  // Each epoch is reported twice (RMC and VTG).
  if (measurement.time_s - last_time_s_ < options_.min_speed_interval_s ||
      steady_driving_.steadySpeed(measurement.time_s) < 0.0)
  {
    return false;
  }
  last_time_s_ = measurement.time_s;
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
  const double cross_mps = north * std::cos(yaw) - east * std::sin(yaw);
  doppler_noise_.addCrossTrack(cross_mps);
  if (!doppler_noise_.learnt())
  {
    return false;  // its noise is not known yet
  }
  const double variance = doppler_noise_.variance(
      0.5 * (measurement.covariance(east_row, east_row) + measurement.covariance(north_row, north_row)));
  const int rows = options_.doppler_course ? 2 : 1;
  Measurement ground_speed = measurement;
  ground_speed.values.resize(rows);
  ground_speed.covariance = filter::MeasurementMatrix::Zero(rows, rows);
  ground_speed.state_indices[0] = filter::kVx;
  ground_speed.values(0) = along_mps;
  ground_speed.covariance(0, 0) = variance;
  if (options_.doppler_course)
  {
    // The across-heading row: linearizeGroundSpeed makes it vy + vx (yaw - the yaw it was taken at).
    ground_speed.state_indices[1] = filter::kVy;
    ground_speed.values(1) = cross_mps;
    ground_speed.covariance(1, 1) = variance;
  }
  last_variance_ = variance;
  ground_speed.mahalanobis_threshold =
      std::min(measurement.mahalanobis_threshold,
               std::sqrt(rows == 2 ? options_.course_gate_chi_square : options_.speed_gate_chi_square));
  measurement = ground_speed;
  ++fused_;
  return true;
}

}  // namespace chair
}  // namespace wheelchair_localization
