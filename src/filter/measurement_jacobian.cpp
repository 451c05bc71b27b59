#include "wheelchair_localization/filter/measurement_jacobian.h"

namespace wheelchair_localization
{
namespace filter
{

MeasurementJacobian MeasurementJacobian::selection(const StateVector& state, const Measurement& measurement)
{
  const int m = measurement.size();
  MeasurementJacobian jacobian;
  jacobian.predicted.resize(m);
  jacobian.state_jacobian.setZero(m, kStateSize);
  jacobian.bias_jacobian.setZero(m, kBiasStateSize);
  for (int r = 0; r < m; ++r)
  {
    const int index = measurement.state_indices[r];
    jacobian.predicted(r) = state(index);
    jacobian.state_jacobian(r, index) = 1.0;
  }
  return jacobian;
}

}  // namespace filter
}  // namespace wheelchair_localization
