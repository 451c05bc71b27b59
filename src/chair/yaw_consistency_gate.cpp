#include "wheelchair_localization/chair/yaw_consistency_gate.h"

#include <cmath>

#include "wheelchair_localization/filter/angles.h"

namespace wheelchair_localization
{
namespace chair
{

YawConsistencyGate::YawConsistencyGate(double window_s, double threshold, double rate_noise_density_rad2ps,
                                       double local_deviation_variance_rad2, double recovery_s)
  : window_s_(window_s)
  , threshold_(threshold)
  , rate_noise_density_(rate_noise_density_rad2ps)
  , local_deviation_variance_(local_deviation_variance_rad2)
  , recovery_s_(recovery_s)
{}

namespace
{
// Rate samples further apart than this (a dropout, a burst of late samples) are not integrated
// across: a turn begun or ended in the gap would look like a disturbed compass. The window restarts.
constexpr double kMaxRateGapS = 0.1;
}  // namespace

void YawConsistencyGate::addRate(double time_s, double yaw_rate_radps)
{
  if (last_rate_time_s_ >= 0.0 && time_s > last_rate_time_s_ + kMaxRateGapS)
  {
    samples_.clear();
    ++rate_gaps_;
  }
  else if (last_rate_time_s_ >= 0.0 && time_s > last_rate_time_s_)
  {
    // Trapezoidal integration between samples.
    integrated_rad_ += 0.5 * (yaw_rate_radps + last_rate_) * (time_s - last_rate_time_s_);
  }
  last_rate_time_s_ = time_s;
  last_rate_ = yaw_rate_radps;
}

void YawConsistencyGate::restartClock()
{
  samples_.clear();
  last_rate_time_s_ = -1.0;
  restart_recovery_ = disturbed_;
}

bool YawConsistencyGate::accept(double time_s, double yaw_rad, double yaw_variance, double jitter_variance,
                                double rate_bias_variance, double predicted_yaw_rad, double predicted_variance)
{
  if (restart_recovery_)
  {
    disturbed_since_s_ = time_s;
    restart_recovery_ = false;
  }
  samples_.push_back(Sample{ time_s, yaw_rad, integrated_rad_ });
  while (samples_.size() > 2 && samples_[1].time_s <= time_s - window_s_)
  {
    samples_.pop_front();
  }
  const Sample& oldest = samples_.front();
  const double span_s = time_s - oldest.time_s;
  bool consistent = true;
  if (span_s >= 0.5 * window_s_)
  {
    const double difference = filter::wrapAngle((yaw_rad - oldest.yaw_rad) - (integrated_rad_ - oldest.integrated_rad));
    // Two yaw samples' noise, each end's place-to-place deviation of an undisturbed field, and the
    // integrated gyro's noise and remaining bias over the span.
    const double variance = 2.0 * (jitter_variance + local_deviation_variance_) + rate_noise_density_ * span_s +
                            rate_bias_variance * span_s * span_s;
    last_statistic_ = difference * difference / variance;
    consistent = last_statistic_ <= threshold_;
  }
  if (!disturbed_)
  {
    if (!consistent)
    {
      disturbed_ = true;
      disturbed_since_s_ = time_s;
      ++disturbances_;
    }
    return !disturbed_;
  }
  // Back only once the compass has tracked the gyro again for the recovery time and its
  // yaw falls within the (meanwhile grown) uncertainty of the filter's own: near steel the
  // disturbance comes and goes as the chair moves, and a short agreement is not enough.
  const double innovation = filter::wrapAngle(yaw_rad - predicted_yaw_rad);
  const bool agrees = innovation * innovation <= threshold_ * (yaw_variance + predicted_variance);
  if (consistent && agrees && time_s - disturbed_since_s_ >= recovery_s_)
  {
    disturbed_ = false;
  }
  else if (!consistent)
  {
    disturbed_since_s_ = time_s;
  }
  return !disturbed_;
}

}  // namespace chair
}  // namespace wheelchair_localization
