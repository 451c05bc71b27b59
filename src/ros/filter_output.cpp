#include "wheelchair_localization/ros/filter_output.h"

#include <tf2_eigen/tf2_eigen.h>

#include "wheelchair_localization/conversion/measurement_conversion.h"

namespace wheelchair_localization
{
namespace ros_interface
{
using conversion::quaternionFromRpy;
namespace
{

template <std::size_t N>
void copyBlock(const filter::StateMatrix& covariance, int offset, int size, boost::array<double, N>& out)
{
  for (int r = 0; r < size; ++r)
  {
    for (int c = 0; c < size; ++c)
    {
      out[r * size + c] = covariance(offset + r, offset + c);
    }
  }
}

}  // namespace

Eigen::Isometry3d statePose(const filter::StateVector& state)
{
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = state.segment<3>(filter::kX);
  pose.linear() =
      quaternionFromRpy(state(filter::kRoll), state(filter::kPitch), state(filter::kYaw)).toRotationMatrix();
  return pose;
}

nav_msgs::Odometry makeOdometry(const filter::StateVector& state, const filter::StateMatrix& covariance,
                                const ros::Time& stamp, const std::string& world_frame,
                                const std::string& base_link_frame)
{
  nav_msgs::Odometry odometry;
  odometry.header.stamp = stamp;
  odometry.header.frame_id = world_frame;
  odometry.child_frame_id = base_link_frame;
  odometry.pose.pose = tf2::toMsg(statePose(state));
  odometry.twist.twist.linear.x = state(filter::kVx);
  odometry.twist.twist.linear.y = state(filter::kVy);
  odometry.twist.twist.linear.z = state(filter::kVz);
  odometry.twist.twist.angular.x = state(filter::kVroll);
  odometry.twist.twist.angular.y = state(filter::kVpitch);
  odometry.twist.twist.angular.z = state(filter::kVyaw);
  copyBlock(covariance, filter::kPositionOffset, 6, odometry.pose.covariance);
  copyBlock(covariance, filter::kLinearVelocityOffset, 6, odometry.twist.covariance);
  return odometry;
}

geometry_msgs::AccelWithCovarianceStamped makeAcceleration(const filter::StateVector& state,
                                                           const filter::StateMatrix& covariance,
                                                           const ros::Time& stamp, const std::string& base_link_frame)
{
  geometry_msgs::AccelWithCovarianceStamped accel;
  accel.header.stamp = stamp;
  accel.header.frame_id = base_link_frame;
  accel.accel.accel.linear.x = state(filter::kAx);
  accel.accel.accel.linear.y = state(filter::kAy);
  accel.accel.accel.linear.z = state(filter::kAz);
  // The state has no angular acceleration; its rows stay zero, as in robot_localization.
  for (int r = 0; r < 6; ++r)
  {
    for (int c = 0; c < 6; ++c)
    {
      accel.accel.covariance[r * 6 + c] = r < 3 && c < 3 ? covariance(filter::kAx + r, filter::kAx + c) : 0.0;
    }
  }
  return accel;
}

geometry_msgs::TransformStamped makeTransform(const Eigen::Isometry3d& parent_from_child, const ros::Time& stamp,
                                              const std::string& parent, const std::string& child)
{
  geometry_msgs::TransformStamped transform = tf2::eigenToTransform(parent_from_child);
  transform.header.stamp = stamp;
  transform.header.frame_id = parent;
  transform.child_frame_id = child;
  return transform;
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
