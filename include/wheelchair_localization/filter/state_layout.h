// The 15-element state vector of robot_localization, kept index-compatible so
// that its 15-boolean `*_config` update vectors select the same quantities.
#ifndef WHEELCHAIR_LOCALIZATION_FILTER_STATE_LAYOUT_H
#define WHEELCHAIR_LOCALIZATION_FILTER_STATE_LAYOUT_H

#include <Eigen/Core>

namespace wheelchair_localization
{
namespace filter
{

// Pose in the world frame (m, rad), velocities and accelerations in the body
// frame (m/s, rad/s, m/s^2): the same convention as robot_localization.
enum StateIndex : int
{
  kX = 0,
  kY,
  kZ,
  kRoll,
  kPitch,
  kYaw,
  kVx,
  kVy,
  kVz,
  kVroll,
  kVpitch,
  kVyaw,
  kAx,
  kAy,
  kAz,
  kStateSize
};

constexpr int kPositionOffset = kX;
constexpr int kOrientationOffset = kRoll;
constexpr int kLinearVelocityOffset = kVx;
constexpr int kAngularVelocityOffset = kVroll;
constexpr int kLinearAccelerationOffset = kAx;

using StateVector = Eigen::Matrix<double, kStateSize, 1>;
using StateMatrix = Eigen::Matrix<double, kStateSize, kStateSize>;

inline bool isAngleIndex(int index)
{
  return index == kRoll || index == kPitch || index == kYaw;
}

// States that two_d_mode pins to zero: everything off the ground plane.
inline bool isOutOfPlaneIndex(int index)
{
  return index == kZ || index == kRoll || index == kPitch || index == kVz || index == kVroll || index == kVpitch ||
         index == kAz;
}

}  // namespace filter
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_FILTER_STATE_LAYOUT_H
