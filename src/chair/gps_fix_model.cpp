#include "wheelchair_localization/chair/gps_fix_model.h"

#include <algorithm>
#include <cmath>

#include "wheelchair_localization/chair/biased_sensor_models.h"
#include "wheelchair_localization/chair/measurement_rows.h"

namespace wheelchair_localization
{
namespace chair
{

using filter::Measurement;

GpsBiasProcess gpsBiasProcess(const GpsFixOptions& options, double receiver_std_m)
{
  const double scale = options.gps_datum_at_first_fix ? 2.0 : 1.0;
  return { receiver_std_m * std::sqrt(scale), options.gps_bias_time_constant_s * scale };
}

GpsFixModel::GpsFixModel(const GpsFixOptions& options)
  : options_(options)
  , error_process_(GpsErrorProcessOptions(), options.gps_white_noise_std_m, options.gps_bias_std_m,
                   options.gps_bias_time_constant_s)
  , jumps_(options.jumps)
  , process_std_m_(gpsBiasProcess(options, options.gps_bias_std_m).std_m)
{}

void GpsFixModel::restartClock()
{
  error_process_.restartClock();
  pending_ = false;
}

void GpsFixModel::addOdometry(double time_s, double forward_speed_mps, double yaw_rad)
{
  error_process_.addOdometry(time_s, forward_speed_mps, yaw_rad);
}

bool GpsFixModel::adjust(Measurement& measurement)
{
  // The filter's bias states take the slowly wandering part of the fix's error: the fix is fused with
  // the white rest of its reported variance; a multipath jump, a step off the dead reckoning or beyond
  // the gate, is not fused.
  const int x_row = findRow(measurement, filter::kX), y_row = findRow(measurement, filter::kY);
  if (x_row >= 0 && y_row >= 0)
  {
    FixAgainstDeadReckoning difference;
    const bool compared =
        error_process_.compare(measurement.time_s, measurement.values(x_row), measurement.values(y_row), difference);
    // Judged by what was learnt before it (its own jump does not widen its test); taught from either way.
    const bool jump = compared && !jumps_.accept(difference);
    if (compared)
    {
      error_process_.learn(difference);
    }
    // The learnt wander rate 2 sigma^2 / tau as a larger sigma at the configured tau: a receiver that
    // wanders faster than configured is trusted less over minutes too, never more.
    const double receiver_std_m = std::sqrt(0.5 * error_process_.wanderRate() * options_.gps_bias_time_constant_s);
    process_std_m_ = gpsBiasProcess(options_, receiver_std_m).std_m;
    if (jump)
    {
      pending_ = false;
      return false;
    }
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
  pending_ = true;
  return measurement.size() > 0;
}

void GpsFixModel::afterUpdate(const filter::UpdateResult& result)
{
  if (pending_)
  {
    gated_ += result.outcome == filter::UpdateOutcome::kRejectedByGate ? 1 : 0;
  }
  pending_ = false;
}

bool GpsFixModel::learnedProcess(filter::BiasStateOptions& process) const
{
  bool changed = false;
  for (int index : { filter::kGpsBiasX, filter::kGpsBiasY })
  {
    filter::BiasStateModel& model = process.models[index];
    if (std::abs(model.initial_std - process_std_m_) > 1e-3 * process_std_m_)
    {
      model.initial_std = process_std_m_;
      changed = true;
    }
  }
  return changed;
}

void GpsFixModel::bringForward(const filter::Ekf& filter, Measurement& measurement, double lag_s)
{
  const filter::StateVector& x = filter.state();
  const double c = std::cos(x(filter::kYaw)), s = std::sin(x(filter::kYaw));
  const double velocity[2] = { c * x(filter::kVx) - s * x(filter::kVy), s * x(filter::kVx) + c * x(filter::kVy) };
  for (int axis = 0; axis < 2; ++axis)
  {
    const int row = findRow(measurement, filter::kX + axis);
    if (row >= 0)
    {
      measurement.values(row) += velocity[axis] * lag_s;
    }
  }
  ++restated_;
}

}  // namespace chair
}  // namespace wheelchair_localization
