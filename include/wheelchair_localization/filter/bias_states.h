// Sensor biases carried in the filter's state beside robot_localization's 15 elements (opt-in): the
// gyro's rate offsets, the wheel odometry's scale errors and the GPS' slowly wandering position error.
// As states they keep their full cross-covariance with the pose, so the heading a gyro bias turns and
// the position a scale error stretches grow with time in the covariance too, and every measurement
// that sees a bias (a still chair's gyro, a GPS fix after a straight run) teaches it.
// The motion model does not see them: they enter through the measurements (a MeasurementJacobian).
#ifndef WHEELCHAIR_LOCALIZATION_FILTER_BIAS_STATES_H
#define WHEELCHAIR_LOCALIZATION_FILTER_BIAS_STATES_H

#include <array>

#include <Eigen/Core>

#include "wheelchair_localization/filter/state_layout.h"

namespace wheelchair_localization
{
namespace filter
{

enum BiasIndex : int
{
  kGyroBiasRoll = 0,  // rad/s added to the gyro's roll rate (likewise pitch, yaw)
  kGyroBiasPitch,
  kGyroBiasYaw,
  kOdometryScale,         // relative error of the wheels' speed: measured = (1 + s) true
  kOdometryYawRateScale,  // relative error of the wheels' yaw rate (wheelbase, tyre scrub)
  kCompassOffset,         // rad added to the compass' yaw: constant over a run (mounting, declination)
  kGpsBiasX,              // m added to a GPS fix (world frame)
  kGpsBiasY,
  kBiasStateSize
};

constexpr int kAugmentedStateSize = kStateSize + kBiasStateSize;

using BiasVector = Eigen::Matrix<double, kBiasStateSize, 1>;
using BiasMatrix = Eigen::Matrix<double, kBiasStateSize, kBiasStateSize>;
using AugmentedVector = Eigen::Matrix<double, kAugmentedStateSize, 1>;
using AugmentedMatrix = Eigen::Matrix<double, kAugmentedStateSize, kAugmentedStateSize>;

// One bias' process: a random walk (time_constant_s = 0; random_walk per sqrt(s)) or a first-order
// Gauss-Markov process that returns to zero with the time constant and holds a stationary standard
// deviation of initial_std (random_walk unused).
struct BiasStateModel
{
  bool enabled = false;
  double initial_std = 0.0;
  double random_walk = 0.0;
  double time_constant_s = 0.0;
};

struct BiasStateOptions
{
  std::array<BiasStateModel, kBiasStateSize> models{};

  bool any() const
  {
    for (const BiasStateModel& model : models)
    {
      if (model.enabled)
      {
        return true;
      }
    }
    return false;
  }
};

// Variance of a disabled bias: it stays at zero, and no measurement may depend on it.
constexpr double kDisabledBiasVariance = 1e-12;

// The bias block's prior (zero mean; diagonal).
BiasMatrix initialBiasCovariance(const BiasStateOptions& options);

// The transition (diagonal: 1 for random walks, exp(-dt/tau) for Gauss-Markov) and process noise of
// dt_s seconds, exact for both processes.
void biasTransition(const BiasStateOptions& options, double dt_s, BiasVector& transition, BiasVector& noise);

}  // namespace filter
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_FILTER_BIAS_STATES_H
