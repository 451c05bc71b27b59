// Stillness from the wheel encoders: the chair is parked when its odometry
// has reported (almost) no motion for a whole window. Encoders count nothing
// when the wheels stand still, unlike a vibrating IMU. ROS-free.
#ifndef WHEELCHAIR_LOCALIZATION_CHAIR_ZERO_VELOCITY_DETECTOR_H
#define WHEELCHAIR_LOCALIZATION_CHAIR_ZERO_VELOCITY_DETECTOR_H

namespace wheelchair_localization
{
namespace chair
{

class ZeroVelocityDetector
{
public:
  ZeroVelocityDetector(double window_s, double speed_threshold_mps, double yaw_rate_threshold_radps)
    : window_s_(window_s)
    , speed_threshold_mps_(speed_threshold_mps)
    , yaw_rate_threshold_radps_(yaw_rate_threshold_radps)
  {}

  // One odometry twist; returns whether the chair is now known to be still.
  bool update(double time_s, double speed_mps, double yaw_rate_radps);
  bool stationary() const { return stationary_; }
  // The odometry stopped (silent, or the clock jumped): stillness must be seen again for a whole window.
  void forget() { still_ = stationary_ = false; }

private:
  double window_s_, speed_threshold_mps_, yaw_rate_threshold_radps_;
  bool still_ = false;
  double still_since_s_ = 0.0;
  bool stationary_ = false;
};

}  // namespace chair
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_CHAIR_ZERO_VELOCITY_DETECTOR_H
