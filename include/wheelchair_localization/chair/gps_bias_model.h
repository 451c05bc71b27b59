// A consumer GPS receiver's error is mostly a slowly wandering offset (minutes)
// plus a little white noise. This keeps that offset as first-order
// Gauss-Markov states (x, y in the world frame) beside the filter: each fix is
// fused as fix - bias with the white part of its variance plus the bias'
// uncertainty, and the same innovation updates the bias, splitting it between
// position and bias in proportion to their uncertainties (the augmented EKF's
// gains with the position-bias cross-covariance left out). The white part is
// the rest of the fix's reported variance, more than a receiver's fix-to-fix
// jitter: that keeps the left-out cross-covariance from making the filter
// overconfident (with the jitter's 0.5 m the simulated quad came out worse). An innovation far
// outside its uncertainty (a multipath jump) is not fused. ROS-free.
#ifndef WHEELCHAIR_LOCALIZATION_CHAIR_GPS_BIAS_MODEL_H
#define WHEELCHAIR_LOCALIZATION_CHAIR_GPS_BIAS_MODEL_H

#include <array>
#include <cstdint>

namespace wheelchair_localization
{
namespace chair
{

class GpsBiasModel
{
public:
  // gate_sigma: innovations beyond this many standard deviations are rejected.
  GpsBiasModel(double time_constant_s, double std_m, double gate_sigma);

  void predict(double time_s);
  // For one axis (0 x, 1 y): adjusts the fix value and variance to fuse; false to reject it.
  // `reported_variance` is the fix's whole variance; the bias' share is taken out of it.
  bool prepare(int axis, double fix_m, double reported_variance, double predicted_m, double predicted_variance,
               double& fused_value, double& fused_variance);
  // The part of a fix's reported variance that is white (fix to fix): what is left after the bias'.
  double whiteVariance(double reported_variance) const;
  // After the update: moves the bias by its share of the innovation.
  void learn(int axis);

  double bias(int axis) const { return bias_[axis]; }
  double variance(int axis) const { return variance_[axis]; }
  std::uint64_t rejected() const { return rejected_; }
  // After a jump of the clock: the bias and its variance stay, the time is forgotten.
  void restartClock() { time_s_ = -1.0; }

private:
  double time_constant_s_, std_m_, gate_sigma_;
  std::array<double, 2> bias_{};
  std::array<double, 2> variance_{};
  std::array<double, 2> pending_innovation_{};
  std::array<double, 2> pending_total_variance_{};
  double time_s_ = -1.0;
  std::uint64_t rejected_ = 0;
};

}  // namespace chair
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_CHAIR_GPS_BIAS_MODEL_H
