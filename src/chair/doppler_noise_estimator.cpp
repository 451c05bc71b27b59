#include "wheelchair_localization/chair/doppler_noise_estimator.h"

#include <algorithm>

namespace wheelchair_localization
{
namespace chair
{

void DopplerNoiseEstimator::addCrossTrack(double cross_track_mps)
{
  sum_squares_ = forgetting_ * sum_squares_ + cross_track_mps * cross_track_mps;
  samples_ = forgetting_ * samples_ + 1.0;
}

double DopplerNoiseEstimator::variance(double reported_variance) const
{
  if (samples_ <= 2.0)
  {
    return reported_variance;
  }
  const double spread = sum_squares_ / (samples_ - 2.0);
  return std::max(reported_variance, spread);
}

}  // namespace chair
}  // namespace wheelchair_localization
