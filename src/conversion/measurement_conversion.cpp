#include "wheelchair_localization/conversion/measurement_conversion.h"

#include <cmath>

namespace wheelchair_localization
{
namespace conversion
{

Vector6d poseVector(const Eigen::Isometry3d& pose)
{
  const Eigen::Matrix3d r = pose.rotation();
  Vector6d v;
  v.head<3>() = pose.translation();
  // ZYX Euler angles; asin is clamped so rounding just past +-1 cannot give NaN.
  v(3) = std::atan2(r(2, 1), r(2, 2));
  v(4) = std::asin(std::max(-1.0, std::min(1.0, -r(2, 0))));
  v(5) = std::atan2(r(1, 0), r(0, 0));
  return v;
}

Eigen::Quaterniond quaternionFromRpy(double roll_rad, double pitch_rad, double yaw_rad)
{
  return Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX());
}

Matrix6d rotateCovariance(const Matrix6d& covariance, const Eigen::Matrix3d& rotation)
{
  Matrix6d b = Matrix6d::Zero();
  b.topLeftCorner<3, 3>() = rotation;
  b.bottomRightCorner<3, 3>() = rotation;
  return b * covariance * b.transpose();
}

void twistInBaseFrame(const Eigen::Isometry3d& base_from_sensor, const Vector6d& twist_sensor,
                      const Matrix6d& covariance_sensor, Vector6d& twist_base, Matrix6d& covariance_base)
{
  const Eigen::Matrix3d r = base_from_sensor.rotation();
  const Eigen::Vector3d angular = r * twist_sensor.tail<3>();
  twist_base.head<3>() = r * twist_sensor.head<3>() - angular.cross(base_from_sensor.translation());
  twist_base.tail<3>() = angular;
  covariance_base = rotateCovariance(covariance_sensor, r);
}

Eigen::Vector3d removeGravity(const Eigen::Vector3d& specific_force_sensor, const Eigen::Quaterniond& world_from_sensor,
                              double gravity_mps2)
{
  return specific_force_sensor - world_from_sensor.conjugate() * Eigen::Vector3d(0.0, 0.0, gravity_mps2);
}

Eigen::Isometry3d PoseSensorState::makeRelative(const Eigen::Isometry3d& pose_world)
{
  if (!has_first_)
  {
    first_inverse_ = pose_world.inverse();
    has_first_ = true;
  }
  return first_inverse_ * pose_world;
}

bool PoseSensorState::differentiate(double time_s, const Eigen::Isometry3d& pose_world,
                                    const Matrix6d& covariance_world, Vector6d& twist_base, Matrix6d& covariance_base)
{
  const bool have_delta = has_previous_ && time_s > previous_time_s_;
  if (have_delta)
  {
    const double dt_s = time_s - previous_time_s_;
    const Eigen::Isometry3d delta = previous_pose_.inverse() * pose_world;
    twist_base = poseVector(delta) / dt_s;
    // Both poses' errors enter the difference; express them in the body frame.
    const Matrix6d summed = covariance_world + previous_covariance_;
    covariance_base = rotateCovariance(summed, pose_world.rotation().transpose()) / (dt_s * dt_s);
  }
  if (!has_previous_ || time_s > previous_time_s_)
  {
    has_previous_ = true;
    previous_time_s_ = time_s;
    previous_pose_ = pose_world;
    previous_covariance_ = covariance_world;
  }
  return have_delta;
}

}  // namespace conversion
}  // namespace wheelchair_localization
