#include "wheelchair_localization/chair/biased_sensor_models.h"

#include <algorithm>
#include <cmath>

namespace wheelchair_localization
{
namespace chair
{

using filter::Measurement;
using filter::MeasurementJacobian;

namespace
{
// Below this speed (m/s) the ground speed's direction, and so its jacobian, is undefined.
constexpr double kMinSpeedForJacobian_mps = 1e-3;
// However small a fix claims its noise, the white part is at least this share of it.
constexpr double kMinWhiteFraction = 0.1;
}  // namespace

double gpsWhiteVariance(double reported_variance_m2, double bias_std_m)
{
  return std::max(reported_variance_m2 - bias_std_m * bias_std_m, kMinWhiteFraction * reported_variance_m2);
}

void linearizeGyroRates(const filter::Ekf& predicted, const Measurement& measurement, MeasurementJacobian& jacobian)
{
  for (int r = 0; r < measurement.size(); ++r)
  {
    const int axis = measurement.state_indices[r] - filter::kVroll;
    if (axis >= 0 && axis < 3)
    {
      jacobian.predicted(r) += predicted.biasState()(filter::kGyroBiasRoll + axis);
      jacobian.bias_jacobian(r, filter::kGyroBiasRoll + axis) = 1.0;
      jacobian.freezeBias(filter::kGyroBiasRoll + axis);
      jacobian.freezePose();
    }
  }
}

void linearizeStillGyroAverage(const filter::Ekf& predicted, int row, MeasurementJacobian& jacobian)
{
  jacobian.predicted(row) += predicted.biasState()(filter::kGyroBiasYaw);
  jacobian.bias_jacobian(row, filter::kGyroBiasYaw) = 1.0;
}

void linearizeCompassYaw(const filter::Ekf& predicted, const Measurement& measurement, MeasurementJacobian& jacobian)
{
  for (int r = 0; r < measurement.size(); ++r)
  {
    if (measurement.state_indices[r] == filter::kYaw)
    {
      jacobian.predicted(r) += predicted.biasState()(filter::kCompassOffset);
      jacobian.bias_jacobian(r, filter::kCompassOffset) = 1.0;
    }
  }
}

void linearizeWheelOdometry(const filter::Ekf& predicted, const Measurement& measurement, bool yaw_rate_scale,
                            MeasurementJacobian& jacobian)
{
  const filter::StateVector& x = predicted.state();
  const filter::BiasVector& b = predicted.biasState();
  for (int r = 0; r < measurement.size(); ++r)
  {
    const int index = measurement.state_indices[r];
    if (index == filter::kVx)
    {
      const double gain = 1.0 + b(filter::kOdometryScale);
      jacobian.predicted(r) = gain * x(filter::kVx);
      jacobian.state_jacobian(r, filter::kVx) = gain;
      jacobian.bias_jacobian(r, filter::kOdometryScale) = x(filter::kVx);
      jacobian.freezeBias(filter::kOdometryScale);
      jacobian.freezePose();
    }
    else if (index == filter::kVyaw)
    {
      const double yaw_rate_error = yaw_rate_scale ? b(filter::kOdometryYawRateScale) : 0.0;
      const double gain = 1.0 + b(filter::kOdometryScale) + yaw_rate_error;
      jacobian.predicted(r) = gain * x(filter::kVyaw);
      jacobian.state_jacobian(r, filter::kVyaw) = gain;
      jacobian.bias_jacobian(r, filter::kOdometryScale) = x(filter::kVyaw);
      jacobian.freezeBias(filter::kOdometryScale);
      jacobian.freezePose();
      if (yaw_rate_scale)
      {
        jacobian.bias_jacobian(r, filter::kOdometryYawRateScale) = x(filter::kVyaw);
        jacobian.freezeBias(filter::kOdometryYawRateScale);
      }
    }
  }
}

void linearizeGpsFix(const filter::Ekf& predicted, const Measurement& measurement, MeasurementJacobian& jacobian)
{
  for (int r = 0; r < measurement.size(); ++r)
  {
    const int axis = measurement.state_indices[r] - filter::kX;
    if (axis == 0 || axis == 1)
    {
      jacobian.predicted(r) += predicted.biasState()(filter::kGpsBiasX + axis);
      jacobian.bias_jacobian(r, filter::kGpsBiasX + axis) = 1.0;
    }
  }
}

void linearizeGroundSpeed(const filter::Ekf& predicted, const Measurement& measurement, MeasurementJacobian& jacobian)
{
  const double vx = predicted.state()(filter::kVx), vy = predicted.state()(filter::kVy);
  const double speed = std::max(std::hypot(vx, vy), kMinSpeedForJacobian_mps);
  for (int r = 0; r < measurement.size(); ++r)
  {
    if (measurement.state_indices[r] == filter::kVx)
    {
      jacobian.predicted(r) = std::hypot(vx, vy);
      jacobian.state_jacobian.row(r).setZero();
      jacobian.state_jacobian(r, filter::kVx) = vx / speed;
      jacobian.state_jacobian(r, filter::kVy) = vy / speed;
    }
    else if (measurement.state_indices[r] == filter::kVy)
    {
      // The velocity across the heading the measurement was taken at: vx sin(yaw - yaw0) + vy cos(...),
      // at yaw = yaw0 (the predicted heading) vy, and vx per radian of heading error.
      jacobian.state_jacobian(r, filter::kYaw) = vx;
    }
  }
}

}  // namespace chair
}  // namespace wheelchair_localization
