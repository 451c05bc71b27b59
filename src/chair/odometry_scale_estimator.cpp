#include "wheelchair_localization/chair/odometry_scale_estimator.h"

#include <algorithm>
#include <cmath>

#include "wheelchair_localization/filter/angles.h"

namespace wheelchair_localization
{
namespace chair
{

namespace
{
// Odometry samples further apart than this are not integrated across (a dropout, a paused bag).
constexpr double kMaxOdometryGapS = SteadyDrivingDetector::kMaxGapS;
}  // namespace

OdometryScaleEstimator::OdometryScaleEstimator(const OdometryScaleOptions& options)
  : options_(options), variance_(options.initial_std * options.initial_std), recent_(options.steady)
{
}

void OdometryScaleEstimator::restartClock()
{
  time_s_ = -1.0;
  recent_.forget();
  last_ground_speed_time_s_ = -1e300;
  anchored_ = false;
}

void OdometryScaleEstimator::predict(double time_s)
{
  if (time_s_ >= 0.0 && time_s > time_s_)
  {
    variance_ += options_.random_walk_per_sqrt_s * options_.random_walk_per_sqrt_s * (time_s - time_s_);
  }
  time_s_ = std::max(time_s_, time_s);
}

void OdometryScaleEstimator::addOdometry(double time_s, double forward_speed_mps, double yaw_rad)
{
  if (!recent_.empty())
  {
    const double dt_s = time_s - recent_.lastTime();
    if (dt_s <= 0.0)
    {
      return;
    }
    if (dt_s <= kMaxOdometryGapS)
    {
      // Trapezoidal in speed, the mean heading of the step (unwrapped).
      const double mean_speed = 0.5 * (forward_speed_mps + recent_.lastSpeed());
      const double mean_yaw = recent_.lastYaw() + 0.5 * filter::wrapAngle(yaw_rad - recent_.lastYaw());
      odometry_x_m_ += mean_speed * dt_s * std::cos(mean_yaw);
      odometry_y_m_ += mean_speed * dt_s * std::sin(mean_yaw);
    }
    else
    {
      anchored_ = false;  // the odometry over the gap is unknown: start a new comparison
    }
  }
  recent_.add(time_s, forward_speed_mps, yaw_rad);
}

void OdometryScaleEstimator::update(double hh, double hy, double yy, double r, double gate_chi_square)
{
  // S = P h h^T + r I; its inverse by Sherman-Morrison: (I - P h h^T / (r + P h^T h)) / r.
  const double denominator = r + variance_ * hh;
  const double nis = (yy - variance_ * hy * hy / denominator) / r;
  ++comparisons_;
  if (!(nis <= gate_chi_square))
  {
    ++rejected_;
    return;
  }
  // K = P h^T S^-1 = P h^T / (r + P h^T h).
  scale_ += variance_ * hy / denominator;
  variance_ *= r / denominator;
}

void OdometryScaleEstimator::addGroundSpeed(double time_s, double speed_mps, double variance_m2ps2)
{
  if (std::abs(time_s - last_ground_speed_time_s_) < options_.min_speed_interval_s)
  {
    return;
  }
  last_ground_speed_time_s_ = time_s;
  const double odometry_speed = recent_.steadySpeed(time_s);
  if (odometry_speed <= 0.0 || !std::isfinite(speed_mps) || !(variance_m2ps2 > 0.0))
  {
    return;
  }
  predict(time_s);
  const double y = speed_mps - scale_ * odometry_speed;
  update(odometry_speed * odometry_speed, odometry_speed * y, y * y, variance_m2ps2, options_.speed_gate_chi_square);
}

void OdometryScaleEstimator::addFix(double time_s, double x_m, double y_m, double reported_variance_m2)
{
  predict(time_s);
  const double white_std2 = options_.gps_white_noise_std_m * options_.gps_white_noise_std_m;
  const double white_variance_m2 =
      reported_variance_m2 * white_std2 / (white_std2 + options_.gps_bias_std_m * options_.gps_bias_std_m);
  const Anchor here{ time_s, x_m, y_m, white_variance_m2, odometry_x_m_, odometry_y_m_ };
  if (!anchored_ || recent_.empty() || time_s - recent_.lastTime() > kMaxOdometryGapS)
  {
    anchor_ = here;
    anchored_ = !recent_.empty();
    return;
  }
  const double interval_s = time_s - anchor_.time_s;
  if (interval_s < options_.window_s)
  {
    return;
  }
  const Anchor start = anchor_;
  anchor_ = here;  // comparisons do not overlap
  const double h[2] = { odometry_x_m_ - start.odometry_x_m, odometry_y_m_ - start.odometry_y_m };
  const double z[2] = { x_m - start.x_m, y_m - start.y_m };
  const double hh = h[0] * h[0] + h[1] * h[1];
  if (hh < options_.min_displacement_m * options_.min_displacement_m)
  {
    return;
  }
  // z = scale h + e, e per axis: the bias' change over the interval and the two fixes' white errors.
  const double bias_change_variance = 2.0 * options_.gps_bias_std_m * options_.gps_bias_std_m *
                                      (1.0 - std::exp(-interval_s / options_.gps_bias_time_constant_s));
  const double r = bias_change_variance + start.white_variance_m2 + here.white_variance_m2;
  const double y[2] = { z[0] - scale_ * h[0], z[1] - scale_ * h[1] };
  update(hh, h[0] * y[0] + h[1] * y[1], y[0] * y[0] + y[1] * y[1], r, options_.gate_chi_square);
}

}  // namespace chair
}  // namespace wheelchair_localization
