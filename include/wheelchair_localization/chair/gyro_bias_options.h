// The gyro's rate bias per axis as a random-walk state of the filter: the IMU's rates measure rate plus
// bias (biased_sensor_models.h), learnt while the chair is still and through the compass. ROS-free.
#ifndef WHEELCHAIR_LOCALIZATION_CHAIR_GYRO_BIAS_OPTIONS_H
#define WHEELCHAIR_LOCALIZATION_CHAIR_GYRO_BIAS_OPTIONS_H

namespace wheelchair_localization
{
namespace chair
{

struct GyroBiasOptions
{
  bool gyro_bias_estimation = false;
  // Orientus datasheet: initial bias < 0.2 deg/s (tripled for a cold or hot start), bias instability
  // 20 deg/h (1e-4 rad/s), which this walk reaches after 40 min.
  double gyro_bias_initial_std_radps = 0.01;
  double gyro_bias_random_walk = 2e-6;  // rad/s per sqrt(s)
  // While the wheels say the chair is still, the gyro's yaw rates are averaged into each zero-velocity
  // update (StillGyroAverage) instead of being fused one by one.
  bool still_gyro_averaging = true;
};

}  // namespace chair
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_CHAIR_GYRO_BIAS_OPTIONS_H
