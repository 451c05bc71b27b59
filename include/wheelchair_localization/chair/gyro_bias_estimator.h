// Gyro bias per axis as a random walk, learnt whenever the chair is known to
// be still (then the gyro reads its bias plus noise), and taken off the IMU's
// angular velocity before it is fused. A scalar Kalman filter per axis beside
// the main filter: while moving, nothing observes the bias separately from the
// yaw rate the odometry also measures with its own (wheelbase) error, so the
// estimate rests on the still periods, as the chair's use (frequent stops) allows.
#ifndef WHEELCHAIR_LOCALIZATION_CHAIR_GYRO_BIAS_ESTIMATOR_H
#define WHEELCHAIR_LOCALIZATION_CHAIR_GYRO_BIAS_ESTIMATOR_H

#include <array>

namespace wheelchair_localization
{
namespace chair
{

class GyroBiasEstimator
{
public:
  GyroBiasEstimator(double initial_std_radps, double random_walk_radps_per_sqrt_s);

  // Grows the uncertainty to time_s (the bias may have wandered).
  void predict(double time_s);
  // A still-chair reading of one axis (0 roll, 1 pitch, 2 yaw) with the gyro's noise variance.
  void observeStill(int axis, double rate_radps, double noise_variance);
  double bias(int axis) const { return bias_[axis]; }
  double variance(int axis) const { return variance_[axis]; }
  int observations() const { return observations_; }
  // After a jump of the clock: the bias and its variance stay, the time is forgotten.
  void restartClock() { time_s_ = -1.0; }

private:
  std::array<double, 3> bias_{};
  std::array<double, 3> variance_{};
  double walk_variance_per_s_;
  double time_s_ = -1.0;
  int observations_ = 0;
};

}  // namespace chair
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_CHAIR_GYRO_BIAS_ESTIMATOR_H
