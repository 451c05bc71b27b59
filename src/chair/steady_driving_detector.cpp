#include "wheelchair_localization/chair/steady_driving_detector.h"

#include <cmath>

#include "wheelchair_localization/filter/angles.h"

namespace wheelchair_localization
{
namespace chair
{

constexpr double SteadyDrivingDetector::kMaxGapS;

void SteadyDrivingDetector::add(double time_s, double forward_speed_mps, double yaw_rad)
{
  if (!recent_.empty() && time_s <= recent_.back().time_s)
  {
    return;
  }
  recent_.push_back({ time_s, forward_speed_mps, yaw_rad });
  while (recent_.front().time_s < time_s - 2.0 * options_.window_s)
  {
    recent_.pop_front();
  }
}

double SteadyDrivingDetector::steadySpeed(double time_s) const
{
  // Steady means the two halves of the window have the same mean speed: single samples jump by a
  // count per period (3 mm in 20 ms is 0.15 m/s), their means over a second do not.
  const double start_s = time_s - options_.window_s, middle_s = time_s - 0.5 * options_.window_s;
  double sums[2] = { 0.0, 0.0 };
  int counts[2] = { 0, 0 };
  double first_s = -1.0, last_s = -1.0, first_yaw = 0.0, last_yaw = 0.0;
  for (const Sample& sample : recent_)
  {
    if (sample.time_s < start_s || sample.time_s > time_s)
    {
      continue;
    }
    if (last_s >= 0.0 && sample.time_s - last_s > kMaxGapS)
    {
      return -1.0;
    }
    if (first_s < 0.0)
    {
      first_s = sample.time_s;
      first_yaw = sample.yaw_rad;
    }
    last_s = sample.time_s;
    last_yaw = sample.yaw_rad;
    const int half = sample.time_s < middle_s ? 0 : 1;
    sums[half] += sample.speed_mps;
    ++counts[half];
  }
  // The samples must cover most of the window (and reach up to the stamp).
  if (counts[0] == 0 || counts[1] == 0 || last_s - first_s < 0.8 * options_.window_s || time_s - last_s > kMaxGapS)
  {
    return -1.0;
  }
  const double first_half = sums[0] / counts[0], second_half = sums[1] / counts[1];
  const double mean = (sums[0] + sums[1]) / (counts[0] + counts[1]);
  const double yaw_rate = std::abs(filter::wrapAngle(last_yaw - first_yaw)) / (last_s - first_s);
  if (mean < options_.min_speed_mps || std::abs(second_half - first_half) > options_.speed_band_mps ||
      yaw_rate > options_.max_yaw_rate_radps)
  {
    return -1.0;
  }
  return mean;
}

}  // namespace chair
}  // namespace wheelchair_localization
