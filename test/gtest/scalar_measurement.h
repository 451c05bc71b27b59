// Test helper: a one-element measurement.
#ifndef WHEELCHAIR_LOCALIZATION_TEST_SCALAR_MEASUREMENT_H
#define WHEELCHAIR_LOCALIZATION_TEST_SCALAR_MEASUREMENT_H

#include <limits>

#include "wheelchair_localization/filter/measurement.h"

inline wheelchair_localization::filter::Measurement scalarMeasurement(
    int index, double value, double variance, double time_s = 0.0, int sensor_id = 0,
    double threshold = std::numeric_limits<double>::max())
{
  wheelchair_localization::filter::Measurement m;
  m.time_s = time_s;
  m.sensor_id = sensor_id;
  m.state_indices[0] = index;
  m.values.resize(1);
  m.values(0) = value;
  m.covariance.resize(1, 1);
  m.covariance(0, 0) = variance;
  m.mahalanobis_threshold = threshold;
  return m;
}

#endif  // WHEELCHAIR_LOCALIZATION_TEST_SCALAR_MEASUREMENT_H
