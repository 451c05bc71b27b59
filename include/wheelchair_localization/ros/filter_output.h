// The filter's state as ROS messages: odometry, acceleration and the transform.
#ifndef WHEELCHAIR_LOCALIZATION_ROS_FILTER_OUTPUT_H
#define WHEELCHAIR_LOCALIZATION_ROS_FILTER_OUTPUT_H

#include <string>

#include <Eigen/Geometry>
#include <geometry_msgs/AccelWithCovarianceStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>

#include "wheelchair_localization/filter/state_layout.h"

namespace wheelchair_localization
{
namespace ros_interface
{

// Pose in `world_frame`, twist in `base_link_frame` (REP-105), full 6x6 covariances.
nav_msgs::Odometry makeOdometry(const filter::StateVector& state, const filter::StateMatrix& covariance,
                                const ros::Time& stamp, const std::string& world_frame,
                                const std::string& base_link_frame);

geometry_msgs::AccelWithCovarianceStamped makeAcceleration(const filter::StateVector& state,
                                                           const filter::StateMatrix& covariance,
                                                           const ros::Time& stamp, const std::string& base_link_frame);

// world_from_base of the state.
Eigen::Isometry3d statePose(const filter::StateVector& state);

geometry_msgs::TransformStamped makeTransform(const Eigen::Isometry3d& parent_from_child, const ros::Time& stamp,
                                              const std::string& parent, const std::string& child);

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_FILTER_OUTPUT_H
