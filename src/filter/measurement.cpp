#include "wheelchair_localization/filter/measurement.h"

namespace wheelchair_localization
{
namespace filter
{

Measurement selectMeasurement(double time_s, int sensor_id, const StateVector& values,
                              const StateMatrix& covariance, const UpdateVector& update_vector,
                              double mahalanobis_threshold)
{
  Measurement m;
  m.time_s = time_s;
  m.sensor_id = sensor_id;
  m.mahalanobis_threshold = mahalanobis_threshold;
  int size = 0;
  for (int i = 0; i < kStateSize; ++i)
  {
    if (update_vector[i])
    {
      m.state_indices[size++] = i;
    }
  }
  m.values.resize(size);
  m.covariance.resize(size, size);
  for (int r = 0; r < size; ++r)
  {
    m.values(r) = values(m.state_indices[r]);
    for (int c = 0; c < size; ++c)
    {
      m.covariance(r, c) = covariance(m.state_indices[r], m.state_indices[c]);
    }
  }
  return m;
}

}  // namespace filter
}  // namespace wheelchair_localization
