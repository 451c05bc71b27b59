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
  const double blended = (prior_samples_ * reported_variance + sum_squares_) / (prior_samples_ + samples_);
  return std::max(reported_variance, blended);
}

}  // namespace chair
}  // namespace wheelchair_localization
