// A measurement of a subset of the state, already expressed in the state's
// frames (pose in the world frame, twist and acceleration in the body frame).
#ifndef WHEELCHAIR_LOCALIZATION_FILTER_MEASUREMENT_H
#define WHEELCHAIR_LOCALIZATION_FILTER_MEASUREMENT_H

#include <array>
#include <limits>

#include <Eigen/Core>

#include "wheelchair_localization/filter/state_layout.h"

namespace wheelchair_localization
{
namespace filter
{

// Fixed maximum sizes keep every measurement on the stack: no allocation per message.
using MeasurementVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kStateSize, 1>;
using MeasurementMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kStateSize, kStateSize>;

struct Measurement
{
  double time_s = 0.0;
  // Index into the caller's sensor table, so rejections can be counted per sensor.
  int sensor_id = 0;
  // Which state element each row measures (the rows of the selection matrix H).
  std::array<int, kStateSize> state_indices{};
  MeasurementVector values;
  MeasurementMatrix covariance;
  // Square root of the largest squared Mahalanobis distance accepted (robot_localization's
  // *_rejection_threshold); the default accepts everything.
  double mahalanobis_threshold = std::numeric_limits<double>::max();

  int size() const { return static_cast<int>(values.size()); }
};

using UpdateVector = std::array<bool, kStateSize>;

// Builds the measurement of the state elements [state_offset, state_offset + n)
// that the update vector (a robot_localization `*_config`) selects, from n
// values and their n x n covariance (a pose block, a twist block, ...).
Measurement selectMeasurement(double time_s, int sensor_id, int state_offset,
                              const Eigen::Ref<const Eigen::VectorXd>& values,
                              const Eigen::Ref<const Eigen::MatrixXd>& covariance, const UpdateVector& update_vector,
                              double mahalanobis_threshold);

}  // namespace filter
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_FILTER_MEASUREMENT_H
