#include "wheelchair_localization/filter/motion_model.h"

#include <cmath>

#include <Eigen/Geometry>

#include "wheelchair_localization/filter/angles.h"

namespace wheelchair_localization
{
namespace filter
{
namespace
{

// Keeps 1/cos(pitch) finite at gimbal lock; the Euler-rate map is singular there.
constexpr double kMinCosPitch = 1e-6;

struct Trig
{
  double sr, cr, sp, cp, sy, cy;
  explicit Trig(const StateVector& x)
    : sr(std::sin(x(kRoll)))
    , cr(std::cos(x(kRoll)))
    , sp(std::sin(x(kPitch)))
    , cp(std::cos(x(kPitch)))
    , sy(std::sin(x(kYaw)))
    , cy(std::cos(x(kYaw)))
  {
    if (std::fabs(cp) < kMinCosPitch)
    {
      cp = std::copysign(kMinCosPitch, cp);
    }
  }
};

Eigen::Matrix3d rotX(double s, double c)
{
  return (Eigen::Matrix3d() << 1, 0, 0, 0, c, -s, 0, s, c).finished();
}
Eigen::Matrix3d rotY(double s, double c)
{
  return (Eigen::Matrix3d() << c, 0, s, 0, 1, 0, -s, 0, c).finished();
}
Eigen::Matrix3d rotZ(double s, double c)
{
  return (Eigen::Matrix3d() << c, -s, 0, s, c, 0, 0, 0, 1).finished();
}
// Derivatives of the elementary rotations with respect to their angle.
Eigen::Matrix3d dRotX(double s, double c)
{
  return (Eigen::Matrix3d() << 0, 0, 0, 0, -s, -c, 0, c, -s).finished();
}
Eigen::Matrix3d dRotY(double s, double c)
{
  return (Eigen::Matrix3d() << -s, 0, c, 0, 0, 0, -c, 0, -s).finished();
}
Eigen::Matrix3d dRotZ(double s, double c)
{
  return (Eigen::Matrix3d() << -s, -c, 0, c, -s, 0, 0, 0, 0).finished();
}

// Body angular rates -> Euler angle rates.
Eigen::Matrix3d eulerRateMap(const Trig& t)
{
  const double tp = t.sp / t.cp;
  return (Eigen::Matrix3d() << 1, t.sr * tp, t.cr * tp, 0, t.cr, -t.sr, 0, t.sr / t.cp, t.cr / t.cp).finished();
}

}  // namespace

StateVector predictState(const StateVector& state, double dt_s)
{
  const Trig t(state);
  const Eigen::Matrix3d rotation = rotZ(t.sy, t.cy) * rotY(t.sp, t.cp) * rotX(t.sr, t.cr);
  const Eigen::Vector3d velocity = state.segment<3>(kVx);
  const Eigen::Vector3d acceleration = state.segment<3>(kAx);
  const Eigen::Vector3d body_rates = state.segment<3>(kVroll);

  StateVector next = state;
  next.segment<3>(kX) += rotation * (velocity * dt_s + 0.5 * acceleration * dt_s * dt_s);
  next.segment<3>(kRoll) += eulerRateMap(t) * body_rates * dt_s;
  next.segment<3>(kVx) += acceleration * dt_s;
  for (int i = kRoll; i <= kYaw; ++i)
  {
    next(i) = wrapAngle(next(i));
  }
  return next;
}

TransitionBlocks transitionBlocks(const StateVector& state, double dt_s)
{
  const Trig t(state);
  const Eigen::Matrix3d rx = rotX(t.sr, t.cr);
  const Eigen::Matrix3d ry = rotY(t.sp, t.cp);
  const Eigen::Matrix3d rz = rotZ(t.sy, t.cy);
  const Eigen::Matrix3d rotation = rz * ry * rx;
  const Eigen::Vector3d displacement_body = state.segment<3>(kVx) * dt_s + 0.5 * state.segment<3>(kAx) * dt_s * dt_s;
  const double wy = state(kVpitch);
  const double wz = state(kVyaw);

  TransitionBlocks f;
  f.position_by_orientation.col(0) = rz * ry * dRotX(t.sr, t.cr) * displacement_body;
  f.position_by_orientation.col(1) = rz * dRotY(t.sp, t.cp) * rx * displacement_body;
  f.position_by_orientation.col(2) = dRotZ(t.sy, t.cy) * ry * rx * displacement_body;
  f.position_by_velocity = rotation * dt_s;
  f.position_by_acceleration = rotation * (0.5 * dt_s * dt_s);

  // d(E omega)/d(roll, pitch); E does not depend on yaw.
  const double tp = t.sp / t.cp;
  const double sec_p = 1.0 / t.cp;
  const double rate_sum = t.sr * wy + t.cr * wz;  // appears in every pitch derivative
  f.orientation_by_orientation.setIdentity();
  f.orientation_by_orientation(0, 0) += (t.cr * tp * wy - t.sr * tp * wz) * dt_s;
  f.orientation_by_orientation(0, 1) += rate_sum * sec_p * sec_p * dt_s;
  f.orientation_by_orientation(1, 0) += (-t.sr * wy - t.cr * wz) * dt_s;
  f.orientation_by_orientation(2, 0) += (t.cr * wy - t.sr * wz) * sec_p * dt_s;
  f.orientation_by_orientation(2, 1) += rate_sum * tp * sec_p * dt_s;
  f.orientation_by_rates = eulerRateMap(t) * dt_s;
  f.velocity_by_acceleration = dt_s;
  return f;
}

StateMatrix transitionJacobian(const StateVector& state, double dt_s)
{
  const TransitionBlocks f = transitionBlocks(state, dt_s);
  StateMatrix jacobian = StateMatrix::Identity();
  jacobian.block<3, 3>(kX, kRoll) = f.position_by_orientation;
  jacobian.block<3, 3>(kX, kVx) = f.position_by_velocity;
  jacobian.block<3, 3>(kX, kAx) = f.position_by_acceleration;
  jacobian.block<3, 3>(kRoll, kRoll) = f.orientation_by_orientation;
  jacobian.block<3, 3>(kRoll, kVroll) = f.orientation_by_rates;
  jacobian.block<3, 3>(kVx, kAx) = Eigen::Matrix3d::Identity() * f.velocity_by_acceleration;
  return jacobian;
}

namespace
{

// F M for any M, touching only the rows F changes (position, orientation, velocity).
StateMatrix leftMultiply(const TransitionBlocks& f, const StateMatrix& m)
{
  StateMatrix result = m;
  result.middleRows<3>(kX).noalias() += f.position_by_orientation * m.middleRows<3>(kRoll);
  result.middleRows<3>(kX).noalias() += f.position_by_velocity * m.middleRows<3>(kVx);
  result.middleRows<3>(kX).noalias() += f.position_by_acceleration * m.middleRows<3>(kAx);
  result.middleRows<3>(kRoll).noalias() = f.orientation_by_orientation * m.middleRows<3>(kRoll);
  result.middleRows<3>(kRoll).noalias() += f.orientation_by_rates * m.middleRows<3>(kVroll);
  result.middleRows<3>(kVx) += f.velocity_by_acceleration * m.middleRows<3>(kAx);
  return result;
}

}  // namespace

StateMatrix propagateCovariance(const TransitionBlocks& f, const StateMatrix& covariance)
{
  // F P F^T = F (F P)^T for symmetric P.
  const StateMatrix fp = leftMultiply(f, covariance);
  return leftMultiply(f, fp.transpose());
}

}  // namespace filter
}  // namespace wheelchair_localization
