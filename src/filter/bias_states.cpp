#include "wheelchair_localization/filter/bias_states.h"

#include <cmath>

namespace wheelchair_localization
{
namespace filter
{

BiasMatrix initialBiasCovariance(const BiasStateOptions& options)
{
  BiasMatrix covariance = BiasMatrix::Zero();
  for (int i = 0; i < kBiasStateSize; ++i)
  {
    const BiasStateModel& model = options.models[i];
    covariance(i, i) =
        model.enabled ? std::max(model.initial_std * model.initial_std, kDisabledBiasVariance) : kDisabledBiasVariance;
  }
  return covariance;
}

void biasTransition(const BiasStateOptions& options, double dt_s, BiasVector& transition, BiasVector& noise)
{
  for (int i = 0; i < kBiasStateSize; ++i)
  {
    const BiasStateModel& model = options.models[i];
    if (!model.enabled)
    {
      transition(i) = 1.0;
      noise(i) = 0.0;
    }
    else if (model.time_constant_s > 0.0)
    {
      const double phi = std::exp(-dt_s / model.time_constant_s);
      transition(i) = phi;
      noise(i) = model.initial_std * model.initial_std * (1.0 - phi * phi);
    }
    else
    {
      transition(i) = 1.0;
      noise(i) = model.random_walk * model.random_walk * dt_s;
    }
  }
}

}  // namespace filter
}  // namespace wheelchair_localization
