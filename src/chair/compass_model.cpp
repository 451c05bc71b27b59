#include "wheelchair_localization/chair/compass_model.h"

#include <algorithm>
#include <cmath>

#include "wheelchair_localization/chair/measurement_rows.h"

namespace wheelchair_localization
{
namespace chair
{

using filter::Measurement;

namespace
{
// A parked chair's compass is fused as if it had moved this far (m): its samples then barely count.
constexpr double kMinCompassTravel_m = 1e-6;
}  // namespace

CompassModel::CompassModel(const CompassOptions& options)
  : options_(options)
  , yaw_gate_(options.magnetic_disturbance_window_s, options.magnetic_disturbance_threshold, options.gyro_noise_density,
              options.compass_local_deviation_std_rad * options.compass_local_deviation_std_rad,
              options.magnetic_disturbance_recovery_s)
  , magnetic_field_(options.magnetic_field)
{}

void CompassModel::restartClock()
{
  yaw_gate_.restartClock();
  magnetic_field_.restartClock();
  last_sample_time_s_ = -1.0;
}

void CompassModel::addRate(double time_s, double yaw_rate_radps)
{
  if (options_.magnetic_disturbance_rejection)
  {
    yaw_gate_.addRate(time_s, yaw_rate_radps);
  }
}

void CompassModel::addMagneticField(double time_s, const double field_body[3], double roll_rad, double pitch_rad)
{
  if (options_.magnetic_field_check)
  {
    magnetic_field_.add(time_s, field_body, roll_rad, pitch_rad, !yaw_gate_.disturbed());
    ++magnetic_field_samples_;
  }
}

double CompassModel::flooredVariance(double device_variance) const
{
  // With a correlation length the floor's share comes with the distance driven instead (placeVariance).
  if (options_.compass_correlation_length_m > 0.0)
  {
    return device_variance;
  }
  const double floor_variance = options_.compass_std_floor_rad * options_.compass_std_floor_rad;
  return std::max(device_variance, floor_variance);  // a larger diagonal keeps R positive semi-definite
}

double CompassModel::placeVariance(double moved_m) const
{
  if (options_.compass_correlation_length_m <= 0.0)
  {
    return 0.0;
  }
  const double deviation_std = std::max(options_.compass_local_deviation_std_rad, options_.compass_std_floor_rad);
  const double samples_per_length = options_.compass_correlation_length_m / std::max(moved_m, kMinCompassTravel_m);
  return deviation_std * deviation_std * std::max(1.0, samples_per_length);
}

void CompassModel::initializing(Measurement& measurement, int row) const
{
  // As adjust fuses a first sample: one correlation length's deviation, or the floor; and the offset's
  // variance (the heading is the sample less the offset). Started as a prior of its own beside the offset's,
  // the heading then seems to be told apart from the offset by the ratio of the two (a heading floor of
  // 0.95 sigma for a 3 deg deviation beside a 1 deg offset, where the exact start gives sigma).
  const double offset_variance = options_.compass_offset_std_rad * options_.compass_offset_std_rad;
  measurement.covariance(row, row) = flooredVariance(measurement.covariance(row, row)) +
                                     placeVariance(options_.compass_correlation_length_m) + offset_variance;
}

bool CompassModel::adjust(const filter::Ekf& predicted, Measurement& measurement, int row, double rate_bias_variance)
{
  // The gate judges the compass by its own accuracy, not by the floored and correlation-inflated variance below.
  const double compass_variance = measurement.covariance(row, row);
  measurement.covariance(row, row) = flooredVariance(compass_variance);
  const bool spatial = options_.compass_correlation_length_m > 0.0;
  if (options_.compass_correlation_time_s > 0.0 || spatial)
  {
    const bool first = last_sample_time_s_ < 0.0;
    const double interval_s = first ? 0.0 : measurement.time_s - last_sample_time_s_;
    if (!first && interval_s <= 0.0)
    {
      // Stamped with (or before) the last compass sample: a driver that stamps on arrival gives a burst one
      // stamp. It adds nothing to what that sample said about an error correlated over seconds, and fused
      // uninflated it would make the heading as confident as a burst is long (the heading NEES of the
      // simulated runs reached 19 when bursts were frequent).
      ++repeats_skipped_;
      removeRow(measurement, row);
      return measurement.size() > 0;
    }
    last_sample_time_s_ = measurement.time_s;
    if (interval_s > 0.0 && interval_s < options_.compass_correlation_time_s)
    {
      measurement.covariance(row, row) *= options_.compass_correlation_time_s / interval_s;
    }
    const double speed_mps = std::hypot(predicted.state()(filter::kVx), predicted.state()(filter::kVy));
    measurement.covariance(row, row) +=
        placeVariance(first ? options_.compass_correlation_length_m : speed_mps * interval_s);
  }
  if (!options_.magnetic_disturbance_rejection)
  {
    return true;
  }
  // The compass as the filter predicts it: the heading plus its offset (a state where compass_offset_std).
  const bool offset = options_.compass_offset_std_rad > 0.0;
  const double predicted_yaw =
      predicted.state()(filter::kYaw) + (offset ? predicted.biasState()(filter::kCompassOffset) : 0.0);
  const double predicted_variance =
      predicted.covariance()(filter::kYaw, filter::kYaw) +
      (offset ? predicted.biasCovariance()(filter::kCompassOffset, filter::kCompassOffset) +
                    2.0 * predicted.augmentedCovariance()(filter::kYaw, filter::kStateSize + filter::kCompassOffset)
              : 0.0);
  bool accept = yaw_gate_.accept(measurement.time_s, measurement.values(row), compass_variance,
                                 options_.compass_yaw_noise_rad * options_.compass_yaw_noise_rad, rate_bias_variance,
                                 predicted_yaw, predicted_variance);
  // The field's own magnitude and dip catch what the gyro cannot see (a parked chair's disturbance).
  accept = accept && !(options_.magnetic_field_check && magnetic_field_.disturbed());
  if (accept)
  {
    return true;
  }
  ++samples_skipped_;
  if (options_.disturbed_yaw_std_rad > 0.0)
  {
    const double floor = options_.disturbed_yaw_std_rad * options_.disturbed_yaw_std_rad;
    setRow(measurement, filter::kYaw, measurement.values(row), std::max(measurement.covariance(row, row), floor));
    return true;
  }
  removeRow(measurement, row);
  return measurement.size() > 0;
}

}  // namespace chair
}  // namespace wheelchair_localization
