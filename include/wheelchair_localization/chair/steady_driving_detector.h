// Whether the chair has been driving steadily straight for the last few seconds, from its wheel
// odometry and the filter's heading: where a GPS ground speed and the wheels' speed can be compared
// without the receiver's latency (an accelerating chair) or the antenna's lever arm (a turning one)
// entering the comparison. ROS-free.
#ifndef WHEELCHAIR_LOCALIZATION_CHAIR_STEADY_DRIVING_DETECTOR_H
#define WHEELCHAIR_LOCALIZATION_CHAIR_STEADY_DRIVING_DETECTOR_H

#include <deque>

namespace wheelchair_localization
{
namespace chair
{

struct SteadyDrivingOptions
{
  // Steady over the steady_window_s before a stamp: the odometry's mean speeds of the window's two
  // halves differ by less than speed_band_mps, the mean is above min_speed_mps and the heading
  // changed by less than max_yaw_rate_radps.
  double window_s = 2.0;
  double speed_band_mps = 0.05;
  double min_speed_mps = 0.5;
  double max_yaw_rate_radps = 0.05;
};

class SteadyDrivingDetector
{
public:
  explicit SteadyDrivingDetector(const SteadyDrivingOptions& options) : options_(options) {}

  // The odometry's forward speed (m/s) at time_s, with the filter's heading (rad) then.
  void add(double time_s, double forward_speed_mps, double yaw_rad);
  // The mean odometry speed over the window before time_s, or a negative value if not steady.
  double steadySpeed(double time_s) const;
  bool empty() const { return recent_.empty(); }
  double lastTime() const { return recent_.back().time_s; }
  double lastSpeed() const { return recent_.back().speed_mps; }
  double lastYaw() const { return recent_.back().yaw_rad; }
  void forget() { recent_.clear(); }

  // Odometry samples further apart than this (s) are not taken as continuous (a dropout, a paused bag).
  static constexpr double kMaxGapS = 1.0;

private:
  struct Sample
  {
    double time_s, speed_mps, yaw_rad;
  };

  SteadyDrivingOptions options_;
  std::deque<Sample> recent_;  // the last two windows; back() is the latest
};

}  // namespace chair
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_CHAIR_STEADY_DRIVING_DETECTOR_H
