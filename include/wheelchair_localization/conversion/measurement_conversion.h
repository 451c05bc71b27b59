// Turns sensor readings (already as Eigen types, in known frames) into filter
// measurements in the state's frames: pose of base_link in the world frame,
// twist and acceleration of base_link in base_link. No ROS here: the
// subscribers extract Eigen types from messages and tf, this does the math.
#ifndef WHEELCHAIR_LOCALIZATION_CONVERSION_MEASUREMENT_CONVERSION_H
#define WHEELCHAIR_LOCALIZATION_CONVERSION_MEASUREMENT_CONVERSION_H

#include <vector>

#include <Eigen/Geometry>

#include "wheelchair_localization/filter/measurement.h"

namespace wheelchair_localization
{
namespace conversion
{

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// x y z roll pitch yaw of a rigid transform (yaw-pitch-roll, ZYX).
Vector6d poseVector(const Eigen::Isometry3d& pose);
// The rotation of roll, pitch, yaw, as Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Quaterniond quaternionFromRpy(double roll_rad, double pitch_rad, double yaw_rad);

// Sigma -> B Sigma B^T with B = diag(R, R): a pose or twist covariance seen from a rotated frame.
Matrix6d rotateCovariance(const Matrix6d& covariance, const Eigen::Matrix3d& rotation);

// Twist of base_link in base_link from the twist of a sensor frame rigidly
// mounted at `base_from_sensor`: omega_b = R omega_s, v_b = R v_s - omega_b x t.
void twistInBaseFrame(const Eigen::Isometry3d& base_from_sensor, const Vector6d& twist_sensor,
                      const Matrix6d& covariance_sensor, Vector6d& twist_base, Matrix6d& covariance_base);

// Body-frame specific force minus gravity: a - R_world_sensor^T (0, 0, g).
Eigen::Vector3d removeGravity(const Eigen::Vector3d& specific_force_sensor, const Eigen::Quaterniond& world_from_sensor,
                              double gravity_mps2);

// Remembers what a pose sensor's `_relative` and `_differential` options need.
class PoseSensorState
{
public:
  // `_relative`: pose relative to the sensor's first pose.
  Eigen::Isometry3d makeRelative(const Eigen::Isometry3d& pose_world);

  // `_differential`: the body-frame twist between the previous pose and this one,
  // as a measurement of the twist states the pose flags map onto (x -> vx, ...).
  // Returns false for the first pose (it only sets the baseline) or a zero time step.
  bool differentiate(double time_s, const Eigen::Isometry3d& pose_world, const Matrix6d& covariance_world,
                     Vector6d& twist_base, Matrix6d& covariance_base);

  void reset() { has_first_ = has_previous_ = false; }

private:
  bool has_first_ = false;
  Eigen::Isometry3d first_inverse_ = Eigen::Isometry3d::Identity();
  bool has_previous_ = false;
  double previous_time_s_ = 0.0;
  Eigen::Isometry3d previous_pose_ = Eigen::Isometry3d::Identity();
  Matrix6d previous_covariance_ = Matrix6d::Zero();
};

}  // namespace conversion
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_CONVERSION_MEASUREMENT_CONVERSION_H
