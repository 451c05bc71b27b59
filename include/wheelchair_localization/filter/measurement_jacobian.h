// A measurement that is not a plain selection of state elements: h(x, b) linearised at the predicted
// state, z ~ h0 + Hx (x - x0) + Hb (b - b0). Models build it from the selection (each row measuring
// its state element, h0 = x0 at that element) and change the rows whose sensor sees a bias: a gyro
// rate h = omega + b_g, a wheel speed h = (1 + s) v, a GPS fix h = p + b_gps. Only for filters with
// bias states (the 15-element default uses the selection alone).
#ifndef WHEELCHAIR_LOCALIZATION_FILTER_MEASUREMENT_JACOBIAN_H
#define WHEELCHAIR_LOCALIZATION_FILTER_MEASUREMENT_JACOBIAN_H

#include <array>

#include <Eigen/Core>

#include "wheelchair_localization/filter/bias_states.h"
#include "wheelchair_localization/filter/measurement.h"

namespace wheelchair_localization
{
namespace filter
{

struct MeasurementJacobian
{
  MeasurementVector predicted;  // h0, one per measurement row
  Eigen::Matrix<double, Eigen::Dynamic, kStateSize, 0, kStateSize, kStateSize> state_jacobian;
  Eigen::Matrix<double, Eigen::Dynamic, kBiasStateSize, 0, kStateSize, kBiasStateSize> bias_jacobian;

  // State elements (pose and twist indices, then kStateSize + bias index) this update may not move:
  // a Schmidt "consider" update, their gain rows zero (the Joseph form keeps the covariance exact for
  // that gain). Rate sensors need it once biases are states: a gyro cannot tell a turn starting from
  // its bias within one sample, nor the wheels an acceleration from their scale, as a chair's
  // accelerations outrun any random-walk rate model; left free, each such innovation would move the
  // bias, and through the bias' correlation with the pose the pose too. So a rate sensor's update
  // moves the rates; the pose follows by integration, and the bias is learnt where the motion is
  // known (a still chair) or from an absolute reference (compass, GPS), through the cross-covariance
  // this update builds.
  std::array<bool, kAugmentedStateSize> frozen{};

  void freezeBias(int bias_index) { frozen[kStateSize + bias_index] = true; }
  void freezePose()
  {
    for (int i = kX; i <= kYaw; ++i)
    {
      frozen[i] = true;
    }
  }

  int size() const { return static_cast<int>(predicted.size()); }

  // The selection: row r measures measurement.state_indices[r] with no bias.
  static MeasurementJacobian selection(const StateVector& state, const Measurement& measurement);
};

}  // namespace filter
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_FILTER_MEASUREMENT_JACOBIAN_H
