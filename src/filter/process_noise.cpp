#include "wheelchair_localization/filter/process_noise.h"

namespace wheelchair_localization
{
namespace filter
{

StateMatrix discreteProcessNoise(const ProcessNoiseModel& model, const StateVector& state, double dt_s)
{
  if (!model.use_dynamic)
  {
    return model.covariance_per_s * dt_s;
  }
  StateMatrix q = model.covariance_per_s;
  const double twist_norm_sq = state.segment<6>(kVx).squaredNorm();
  q.topLeftCorner<6, 6>() = model.dynamic_covariance_per_s.topLeftCorner<6, 6>() * twist_norm_sq;
  return q * dt_s;
}

}  // namespace filter
}  // namespace wheelchair_localization
