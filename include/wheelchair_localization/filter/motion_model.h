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

// F = df/dx at `state`, analytic (including the derivatives of R and E with
// respect to the angles), for P = F P F^T + Q.
StateMatrix transitionJacobian(const StateVector& state, double dt_s);

}  // namespace filter
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_FILTER_MOTION_MODEL_H
