#include "wheelchair_localization/chair/zero_velocity_detector.h"

#include <cmath>

namespace wheelchair_localization
{
namespace chair
{

bool ZeroVelocityDetector::update(double time_s, double speed_mps, double yaw_rate_radps)
{
  const bool still =
      std::abs(speed_mps) <= speed_threshold_mps_ && std::abs(yaw_rate_radps) <= yaw_rate_threshold_radps_;
  if (!still)
  {
    still_ = stationary_ = false;
    return false;
  }
  if (!still_)
  {
    still_ = true;
    still_since_s_ = time_s;
  }
  stationary_ = time_s - still_since_s_ >= window_s_;
  return stationary_;
}

}  // namespace chair
}  // namespace wheelchair_localization
