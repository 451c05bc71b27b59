#include "wheelchair_localization/chair/still_gyro_average.h"

#include <algorithm>
#include <cmath>

namespace wheelchair_localization
{
namespace chair
{

namespace
{
// Averages are fused only once the scatter has this many degrees of freedom (a tenth of a second of a
// 100 Hz gyro, at the first stop): from 1 or 2 the scatter may be a tenth of the truth.
constexpr int kMinScatterDof = 10;
// The normal quantile of the scatter's one-sided bound (10 %).
constexpr double kScatterBoundZ = -1.2816;

// The variance that `squares` over `dof` degrees of freedom exceeds only one time in ten: the scatter over
// the chi-square distribution's 10 % quantile (Wilson and Hilferty's approximation, within 1 % from 10
// degrees of freedom on). An average weighed by the scatter itself would be too confident as often as
// the scatter is low, early in a stop where it is least certain, and would outweigh every later one;
// the bound is 2 times the scatter at 10 degrees of freedom, 1.3 at 50, 1.1 at 400.
double varianceBound(double squares, int dof)
{
  const double k = static_cast<double>(dof);
  const double c = 2.0 / (9.0 * k);
  const double root = 1.0 - c + kScatterBoundZ * std::sqrt(c);
  return squares / (k * root * root * root);
}
}  // namespace

void StillGyroAverage::add(double rate_radps, double reported_variance_rad2ps2)
{
  ++pending_count_;
  pending_sum_ += rate_radps;
  pending_reported_sum_ += reported_variance_rad2ps2;
  last_reported_variance_ = reported_variance_rad2ps2;
  ++stop_count_;
  const double delta = rate_radps - stop_mean_;
  stop_mean_ += delta / stop_count_;
  stop_squares_ += delta * (rate_radps - stop_mean_);
}

int StillGyroAverage::scatterDof() const
{
  return pooled_dof_ + std::max(stop_count_ - 1, 0);
}

bool StillGyroAverage::ready() const
{
  return pending_count_ > 0 && scatterDof() >= kMinScatterDof;
}

double StillGyroAverage::sampleVariance() const
{
  const double reported = pending_count_ > 0 ? pending_reported_sum_ / pending_count_ : last_reported_variance_;
  const int dof = scatterDof();
  return dof >= kMinScatterDof ? std::max(reported, varianceBound(pooled_squares_ + stop_squares_, dof)) : reported;
}

double StillGyroAverage::meanVariance() const
{
  return pending_count_ > 0 ? sampleVariance() / pending_count_ : 0.0;
}

void StillGyroAverage::take()
{
  samples_averaged_ += static_cast<std::uint64_t>(pending_count_);
  pending_count_ = 0;
  pending_sum_ = pending_reported_sum_ = 0.0;
}

void StillGyroAverage::endStop()
{
  samples_dropped_ += static_cast<std::uint64_t>(pending_count_);
  pending_count_ = 0;
  pending_sum_ = pending_reported_sum_ = 0.0;
  if (stop_count_ > 1)
  {
    pooled_squares_ += stop_squares_;
    pooled_dof_ += stop_count_ - 1;
  }
  stop_count_ = 0;
  stop_mean_ = stop_squares_ = 0.0;
}

}  // namespace chair
}  // namespace wheelchair_localization
