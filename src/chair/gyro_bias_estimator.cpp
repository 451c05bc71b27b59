#include "wheelchair_localization/chair/gyro_bias_estimator.h"

#include <algorithm>

namespace wheelchair_localization
{
namespace chair
{

GyroBiasEstimator::GyroBiasEstimator(double initial_std_radps, double random_walk_radps_per_sqrt_s)
  : walk_variance_per_s_(random_walk_radps_per_sqrt_s * random_walk_radps_per_sqrt_s)
{
  variance_.fill(initial_std_radps * initial_std_radps);
}

void GyroBiasEstimator::predict(double time_s)
{
  if (time_s_ >= 0.0 && time_s > time_s_)
  {
    for (double& variance : variance_)
    {
      variance += walk_variance_per_s_ * (time_s - time_s_);
    }
  }
  time_s_ = std::max(time_s_, time_s);
}

void GyroBiasEstimator::observeStill(int axis, double rate_radps, double noise_variance)
{
  const double gain = variance_[axis] / (variance_[axis] + std::max(noise_variance, 1e-12));
  bias_[axis] += gain * (rate_radps - bias_[axis]);
  variance_[axis] *= 1.0 - gain;
  ++observations_;
}

}  // namespace chair
}  // namespace wheelchair_localization
