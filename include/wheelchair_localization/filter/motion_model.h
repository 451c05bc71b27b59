// Omnidirectional constant-acceleration kinematics of robot_localization's
// state: body-frame velocity and acceleration carried into the world frame by
// the body's orientation (roll, pitch, yaw as Rz(yaw) Ry(pitch) Rx(roll)).
#ifndef WHEELCHAIR_LOCALIZATION_FILTER_MOTION_MODEL_H
#define WHEELCHAIR_LOCALIZATION_FILTER_MOTION_MODEL_H

#include "wheelchair_localization/filter/state_layout.h"

namespace wheelchair_localization
{
namespace filter
{

// x(t + dt) = f(x(t), dt):
//   position    += R(rpy) (v dt + a dt^2 / 2)
//   rpy         += E(roll, pitch) omega dt     (E maps body rates to Euler rates)
//   v           += a dt
// Angular velocity and acceleration are held constant. Angles are wrapped.
StateVector predictState(const StateVector& state, double dt_s);

// The non-trivial 3x3 blocks of F = df/dx over the state's five 3-blocks
// (position, orientation, velocity, angular velocity, acceleration); every
// other block is 0 or I. Analytic, including dR/d(angles) and dE/d(angles).
struct TransitionBlocks
{
  Eigen::Matrix3d position_by_orientation;     // d position / d rpy
  Eigen::Matrix3d position_by_velocity;        // R dt
  Eigen::Matrix3d position_by_acceleration;    // R dt^2 / 2
  Eigen::Matrix3d orientation_by_orientation;  // I + d(E omega)/d rpy dt
  Eigen::Matrix3d orientation_by_rates;        // E dt
  double velocity_by_acceleration;             // dt (times I)
};

TransitionBlocks transitionBlocks(const StateVector& state, double dt_s);

// F as a dense matrix (for tests and readers); the filter uses the blocks.
StateMatrix transitionJacobian(const StateVector& state, double dt_s);

// F P F^T using F's block structure: about a fifth of the dense product's work.
StateMatrix propagateCovariance(const TransitionBlocks& f, const StateMatrix& covariance);

}  // namespace filter
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_FILTER_MOTION_MODEL_H
