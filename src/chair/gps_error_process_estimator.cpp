#include "wheelchair_localization/chair/gps_error_process_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "wheelchair_localization/chair/steady_driving_detector.h"
#include "wheelchair_localization/filter/angles.h"

namespace wheelchair_localization
{
namespace chair
{

namespace
{
// A fix this close (s) to the lag's time stands for it (fixes come once a second, a little jittered).
constexpr double kLagToleranceS = 0.3;
// Fix pairs at the short lag before a jump is judged by the jitter they show: ten, as for the Doppler's
// spread (DopplerNoiseEstimator). Until then the configured jitter may be far below a receiver's.
constexpr double kJumpTestPairs = 10.0;
}  // namespace

GpsErrorProcessEstimator::GpsErrorProcessEstimator(const GpsErrorProcessOptions& options, double white_std_m,
                                                   double bias_std_m, double bias_time_constant_s)
  : options_(options)
  , white_variance_(white_std_m * white_std_m)
  , configured_rate_(2.0 * bias_std_m * bias_std_m / bias_time_constant_s)
  , forgetting_(1.0 - 1.0 / options.memory_fixes)
{}

void GpsErrorProcessEstimator::restartClock()
{
  odometry_time_s_ = -1.0;
  history_.clear();
  ++dead_reckoning_epoch_;
}

void GpsErrorProcessEstimator::addOdometry(double time_s, double forward_speed_mps, double yaw_rad)
{
  if (odometry_time_s_ >= 0.0)
  {
    const double dt_s = time_s - odometry_time_s_;
    if (dt_s <= 0.0)
    {
      return;
    }
    if (dt_s > SteadyDrivingDetector::kMaxGapS)
    {
      history_.clear();  // what the chair did in the gap is unknown: the differences start again
      ++dead_reckoning_epoch_;
    }
    else
    {
      const double mean_speed = 0.5 * (forward_speed_mps + odometry_speed_mps_);
      const double mean_yaw = odometry_yaw_rad_ + 0.5 * filter::wrapAngle(yaw_rad - odometry_yaw_rad_);
      dead_reckoning_x_m_ += mean_speed * dt_s * std::cos(mean_yaw);
      dead_reckoning_y_m_ += mean_speed * dt_s * std::sin(mean_yaw);
      distance_m_ += std::abs(mean_speed) * dt_s;
    }
  }
  odometry_time_s_ = time_s;
  odometry_speed_mps_ = forward_speed_mps;
  odometry_yaw_rad_ = yaw_rad;
}

const GpsErrorProcessEstimator::Difference* GpsErrorProcessEstimator::atLag(double time_s, double lag_s) const
{
  const Difference* best = nullptr;
  for (const Difference& earlier : history_)
  {
    const double off_s = std::abs(time_s - lag_s - earlier.time_s);
    if (off_s <= kLagToleranceS && (best == nullptr || off_s < std::abs(time_s - lag_s - best->time_s)))
    {
      best = &earlier;
    }
  }
  return best;
}

void GpsErrorProcessEstimator::accumulate(FadedMean& mean, const Difference& earlier, const Difference& later) const
{
  const double dx = later.x_m - earlier.x_m, dy = later.y_m - earlier.y_m;
  mean.sum = forgetting_ * mean.sum + 0.25 * (dx * dx + dy * dy);  // per axis, halved: V(L)
  mean.weight = forgetting_ * mean.weight + 1.0;
}

bool GpsErrorProcessEstimator::compare(double time_s, double x_m, double y_m, FixAgainstDeadReckoning& difference) const
{
  if (odometry_time_s_ < 0.0 || time_s - odometry_time_s_ > SteadyDrivingDetector::kMaxGapS)
  {
    return false;  // no dead reckoning to compare with
  }
  difference = { time_s,
                 x_m - dead_reckoning_x_m_,
                 y_m - dead_reckoning_y_m_,
                 distance_m_,
                 dead_reckoning_epoch_,
                 jumpTestOneSecondVariance(),
                 jumpTestWanderRate() };
  return true;
}

double GpsErrorProcessEstimator::seenValue(const FadedMean& mean) const
{
  // The fixes' own mean, widened as a Student-t's variance is for few samples.
  return mean.weight > kJumpTestPairs ? mean.sum / (mean.weight - 2.0) : 0.0;
}

double GpsErrorProcessEstimator::jumpTestOneSecondVariance() const
{
  if (short_.weight < kJumpTestPairs)
  {
    return std::numeric_limits<double>::infinity();  // the jitter is not known yet: nothing is a jump
  }
  return std::max(structureValue(short_, options_.short_lag_s), seenValue(short_));
}

double GpsErrorProcessEstimator::jumpTestWanderRate() const
{
  const double seen_rise = seenValue(long_) - seenValue(short_);
  return std::max(wanderRate(), 2.0 * seen_rise / (options_.long_lag_s - options_.short_lag_s));
}

void GpsErrorProcessEstimator::learn(const FixAgainstDeadReckoning& difference)
{
  if (difference.dead_reckoning_epoch != dead_reckoning_epoch_)
  {
    return;  // compared with a dead reckoning that has restarted since
  }
  const Difference here{ difference.time_s, difference.x_m, difference.y_m };
  if (const Difference* earlier = atLag(here.time_s, options_.short_lag_s))
  {
    accumulate(short_, *earlier, here);
  }
  if (const Difference* earlier = atLag(here.time_s, options_.long_lag_s))
  {
    accumulate(long_, *earlier, here);
  }
  history_.push_back(here);
  while (!history_.empty() && history_.front().time_s < here.time_s - options_.long_lag_s - 1.0)
  {
    history_.pop_front();
  }
}

void GpsErrorProcessEstimator::addFix(double time_s, double x_m, double y_m)
{
  FixAgainstDeadReckoning difference;
  if (compare(time_s, x_m, y_m, difference))
  {
    learn(difference);
  }
}

double GpsErrorProcessEstimator::structureValue(const FadedMean& mean, double lag_s) const
{
  const double prior = options_.prior_fixes;
  return (prior * (white_variance_ + 0.5 * configured_rate_ * lag_s) + mean.sum) / (prior + mean.weight);
}

double GpsErrorProcessEstimator::wanderRate() const
{
  const double rise = structureValue(long_, options_.long_lag_s) - structureValue(short_, options_.short_lag_s);
  const double rate = 2.0 * rise / (options_.long_lag_s - options_.short_lag_s);
  return std::max(configured_rate_, rate);
}

}  // namespace chair
}  // namespace wheelchair_localization
