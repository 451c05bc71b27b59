#include "wheelchair_localization/filter/measurement.h"

namespace wheelchair_localization
{
namespace filter
{

Measurement selectMeasurement(double time_s, int sensor_id, int state_offset,
                              const Eigen::Ref<const Eigen::VectorXd>& values,
                              const Eigen::Ref<const Eigen::MatrixXd>& covariance, const UpdateVector& update_vector,
                              double mahalanobis_threshold)
{
  Measurement m;
  m.time_s = time_s;
  m.sensor_id = sensor_id;
  m.mahalanobis_threshold = mahalanobis_threshold;
  std::array<int, kStateSize> rows{};  // row of `values` for each measured element
  int size = 0;
  for (int row = 0; row < values.size(); ++row)
  {
    if (update_vector[state_offset + row])
    {
      m.state_indices[size] = state_offset + row;
      rows[size++] = row;
    }
  }
  m.values.resize(size);
  m.covariance.resize(size, size);
  for (int r = 0; r < size; ++r)
  {
    m.values(r) = values(rows[r]);
    for (int c = 0; c < size; ++c)
    {
      m.covariance(r, c) = covariance(rows[r], rows[c]);
    }
  }
  return m;
}

}  // namespace filter
}  // namespace wheelchair_localization
