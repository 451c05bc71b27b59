#include "wheelchair_localization/ros/ekf_engine.h"

#include <utility>

#include <tf2_eigen/tf2_eigen.h>

#include "wheelchair_localization/ros/filter_output.h"

namespace wheelchair_localization
{
namespace ros_interface
{
using conversion::poseVector;
using conversion::rotateCovariance;

EkfEngine::EkfEngine(const EkfNodeParameters& parameters, std::shared_ptr<TransformLookup> transforms)
  : parameters_(parameters)
  , scheduler_(parameters.ekfOptions(), parameters.schedulerOptions())
  , transforms_(transforms ? std::move(transforms) : std::make_shared<TransformLookup>())
{
  if (parameters_.chair_model.any())
  {
    chair_model_.reset(new chair::ChairModel(parameters_.chair_model));
    scheduler_.setAdjuster(chair_model_.get());
  }
  const FrameNames frames{ parameters_.world_frame, parameters_.base_link_frame };
  for (std::size_t i = 0; i < parameters_.sensors.size(); ++i)
  {
    sensors_.emplace_back(new SensorSubscriber(parameters_.sensors[i], static_cast<int>(i), frames,
                                               parameters_.gravitational_acceleration_mps2,
                                               parameters_.transform_timeout_s, *transforms_, scheduler_.filter(),
                                               [this](const filter::Measurement& m) { enqueue(m); }));
  }
}

void EkfEngine::enqueue(const filter::Measurement& measurement)
{
  if (enabled_)
  {
    if (chair_model_)
    {
      chair_model_->noteArrival(measurement, ros::Time::now().toSec());
    }
    scheduler_.enqueue(measurement);
  }
}

void EkfEngine::cycle(const ros::Time& now, const ros::Time& previous_cycle, CycleOutput& output)
{
  output.has_odometry = output.has_acceleration = output.has_transform = false;
  if (!previous_cycle.isZero() && now < previous_cycle)
  {
    onTimeJumpedBack(now, previous_cycle);
  }
  for (auto& sensor : sensors_)
  {
    sensor->retryWaiting(now);
  }
  if (enabled_)
  {
    scheduler_.integrateUpTo(now.toSec());
    makeOutput(now, output);
  }
  if (chair_model_)
  {
    reportChairFallbacks(now);
  }
}

void EkfEngine::onTimeJumpedBack(const ros::Time& now, const ros::Time& previous_cycle)
{
  const double jump_s = (previous_cycle - now).toSec();
  if (parameters_.reset_on_time_jump)
  {
    ROS_WARN_STREAM("ekf_node: time jumped back by " << jump_s << " s; resetting (reset_on_time_jump)");
    reset();
    return;
  }
  // robot_localization would now ignore every message until the clock caught up again (each older
  // than its sensor's last): the chair has not moved with the clock, so its estimate is kept.
  ROS_WARN_STREAM("ekf_node: time jumped back by " << jump_s << " s; the estimate is kept and now holds at "
                                                   << now.toSec() << " (reset_on_time_jump would reset it)");
  scheduler_.restampState(now.toSec(), previous_cycle.toSec());
  for (auto& sensor : sensors_)
  {
    sensor->reset();
  }
}

void EkfEngine::reportChairFallbacks(const ros::Time& now)
{
  const chair::ChairModelStatus status = chair_model_->status(now.toSec());
  const bool silent[3] = { status.imu_silent, status.odometry_silent, status.gps_silent };
  const char* what[3] = { chair_model_->options().wheels.prefer_gyro_yaw_rate
                              ? "no gyro (IMU silent): the wheels' yaw rate is fused (prefer_gyro_yaw_rate suspended)"
                              : "no gyro (IMU silent)",
                          "no wheel odometry: zero-velocity updates and gyro-bias learning paused, the IMU keeps "
                          "the heading",
                          "no GPS: position from the wheels and the IMU alone" };
  for (int i = 0; i < 3; ++i)
  {
    if (silent[i] != chair_fallback_active_[i])
    {
      chair_fallback_active_[i] = silent[i];
      if (silent[i])
      {
        ROS_WARN_STREAM("ekf_node: wheelchair model: " << what[i]);
      }
      else
      {
        ROS_INFO_STREAM("ekf_node: wheelchair model: " << (i == 0   ? "gyro"
                                                           : i == 1 ? "wheel odometry"
                                                                    : "GPS")
                                                       << " back");
      }
    }
  }
}

void EkfEngine::makeOutput(const ros::Time& now, CycleOutput& output)
{
  const filter::Ekf& ekf = scheduler_.filter();
  if (!ekf.isInitialized())
  {
    return;
  }
  filter::StateVector state = ekf.state();
  filter::StateMatrix covariance = ekf.covariance();
  ros::Time stamp(scheduler_.stateTime());
  if (parameters_.predict_to_current_time && now.toSec() > scheduler_.stateTime())
  {
    ekf.extrapolate(now.toSec() - scheduler_.stateTime(), state, covariance);
    stamp = now;
  }
  else if (scheduler_.stateRevision() == last_published_revision_)
  {
    return;  // nothing new since the last cycle: do not repeat the same message
  }
  last_published_revision_ = scheduler_.stateRevision();
  output.odometry = makeOdometry(state, covariance, stamp, parameters_.world_frame, parameters_.base_link_frame);
  output.has_odometry = true;
  if (parameters_.publish_acceleration)
  {
    output.acceleration = makeAcceleration(state, covariance, stamp, parameters_.base_link_frame);
    output.has_acceleration = true;
  }
  // tf keeps one transform per stamp (Noetic warns of TF_REPEATED_DATA): a state corrected at the same time
  // (a late measurement) is published as odometry, its transform only once the time moves on.
  if (parameters_.publish_tf && stamp != last_transform_stamp_ && makeTransform(state, stamp, output.transform))
  {
    last_transform_stamp_ = stamp;
    transforms_->addOwn(output.transform);
    output.has_transform = true;
  }
}

bool EkfEngine::makeTransform(const filter::StateVector& state, const ros::Time& stamp,
                              geometry_msgs::TransformStamped& transform)
{
  const ros::Time tf_stamp = stamp + ros::Duration(parameters_.transform_time_offset_s);
  const Eigen::Isometry3d world_from_base = statePose(state);
  if (parameters_.world_frame == parameters_.odom_frame)
  {
    transform =
        ros_interface::makeTransform(world_from_base, tf_stamp, parameters_.odom_frame, parameters_.base_link_frame);
    return true;
  }
  // world is map: publish map -> odom so that map -> odom -> base_link equals our estimate.
  Eigen::Isometry3d odom_from_base;
  if (!transforms_->lookup(parameters_.odom_frame, parameters_.base_link_frame, stamp, odom_from_base))
  {
    ROS_WARN_STREAM_THROTTLE(5.0, "ekf_node: no transform " << parameters_.base_link_frame << " -> "
                                                            << parameters_.odom_frame << ": " << parameters_.map_frame
                                                            << " -> " << parameters_.odom_frame << " not published");
    return false;
  }
  transform = ros_interface::makeTransform(world_from_base * odom_from_base.inverse(), tf_stamp, parameters_.map_frame,
                                           parameters_.odom_frame);
  return true;
}

bool EkfEngine::applyPose(const geometry_msgs::PoseWithCovarianceStamped& pose)
{
  Eigen::Isometry3d pose_frame;
  tf2::fromMsg(pose.pose.pose, pose_frame);
  Eigen::Isometry3d world_from_frame;
  const std::string frame =
      pose.header.frame_id.empty() ? parameters_.world_frame : stripLeadingSlash(pose.header.frame_id);
  if (!transforms_->lookup(parameters_.world_frame, frame, pose.header.stamp, world_from_frame))
  {
    ROS_ERROR_STREAM("ekf_node: set_pose in frame '" << frame << "' cannot be brought into '" << parameters_.world_frame
                                                     << "'; ignored");
    return false;
  }
  filter::StateVector state = filter::StateVector::Zero();
  state.head<6>() = poseVector(world_from_frame * pose_frame);
  filter::StateMatrix covariance = parameters_.initial_estimate_covariance;
  covariance.topLeftCorner<6, 6>() =
      rotateCovariance(Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(pose.pose.covariance.data()),
                       world_from_frame.rotation());
  const double time_s = pose.header.stamp.isZero() ? ros::Time::now().toSec() : pose.header.stamp.toSec();
  for (auto& sensor : sensors_)
  {
    sensor->reset();
  }
  scheduler_.setState(state, covariance, time_s);
  ROS_INFO_STREAM("ekf_node: pose set to " << state.head<6>().transpose());
  return true;
}

void EkfEngine::reset()
{
  scheduler_.reset();
  transforms_->clear();
  for (auto& sensor : sensors_)
  {
    sensor->reset();
  }
}

void EkfEngine::onMagneticField(const sensor_msgs::MagneticField& field)
{
  if (!chair_model_ || !parameters_.chair_model.compass.magnetic_field_check)
  {
    return;
  }
  Eigen::Isometry3d base_from_sensor;
  if (!transforms_->lookup(parameters_.base_link_frame, field.header.frame_id, field.header.stamp, base_from_sensor))
  {
    ROS_WARN_STREAM_THROTTLE(5.0, "ekf_node: no transform " << parameters_.base_link_frame << " <- "
                                                            << field.header.frame_id << " for the magnetic field");
    return;
  }
  const geometry_msgs::Vector3& b = field.magnetic_field;
  const Eigen::Vector3d body = base_from_sensor.linear() * Eigen::Vector3d(b.x, b.y, b.z);
  const double field_body[3] = { body.x(), body.y(), body.z() };
  const filter::StateVector& state = scheduler_.filter().state();
  chair_model_->addMagneticField(field.header.stamp.toSec(), field_body, state(filter::kRoll), state(filter::kPitch));
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
