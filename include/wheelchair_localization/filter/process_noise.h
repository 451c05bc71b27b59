#ifndef WHEELCHAIR_LOCALIZATION_FILTER_PROCESS_NOISE_H
#define WHEELCHAIR_LOCALIZATION_FILTER_PROCESS_NOISE_H

#include "wheelchair_localization/filter/state_layout.h"

namespace wheelchair_localization
{
namespace filter
{

struct ProcessNoiseModel
{
  // Continuous-time spectral densities: the Q added per second of prediction.
  StateMatrix covariance_per_s = StateMatrix::Identity() * 1e-3;
  // With dynamic noise, the pose block comes from this matrix scaled by the
  // squared norm of the body twist (vx..vyaw), so a robot at rest accrues no
  // pose uncertainty and a fast one accrues more; other blocks are unchanged.
  bool use_dynamic = false;
  StateMatrix dynamic_covariance_per_s = StateMatrix::Identity() * 1e-3;
};

// Q for a prediction of dt_s seconds from `state`.
StateMatrix discreteProcessNoise(const ProcessNoiseModel& model, const StateVector& state, double dt_s);

}  // namespace filter
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_FILTER_PROCESS_NOISE_H
