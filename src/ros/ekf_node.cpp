#include "wheelchair_localization/ros/ekf_node.h"

#include <algorithm>

#include <tf2_eigen/tf2_eigen.h>

#include "wheelchair_localization/ros/filter_output.h"
#include "wheelchair_localization/ros/parameter_reading.h"

namespace wheelchair_localization
{
namespace ros_interface
{

EkfNode::EkfNode(ros::NodeHandle& nh, const EkfNodeParameters& parameters)
  : parameters_(parameters)
  , scheduler_(parameters.ekfOptions(), parameters.schedulerOptions())
  , cycles_(nh, parameters.frequency_hz,
            [this](const ros::Time& now, const ros::Time& previous_cycle) { cycle(now, previous_cycle); })
  , transforms_(&cycles_.queue())
  , enabled_(!parameters.disabled_at_startup)
{
  if (parameters_.chair_model.any())
  {
    chair_model_.reset(new chair::ChairModel(parameters_.chair_model));
    scheduler_.setAdjuster(chair_model_.get());
  }
  const FrameNames frames{ parameters_.world_frame, parameters_.base_link_frame };
  // Every callback of ours runs in the network thread, between its reads (see spin()).
  ros::NodeHandle node_nh(nh);
  node_nh.setCallbackQueue(&cycles_.queue());
  for (std::size_t i = 0; i < parameters_.sensors.size(); ++i)
  {
    sensors_.emplace_back(new SensorSubscriber(node_nh, parameters_.sensors[i], static_cast<int>(i), frames,
                                               parameters_.gravitational_acceleration_mps2,
                                               parameters_.transform_timeout_s, transforms_, scheduler_.filter(),
                                               [this](const filter::Measurement& m) { enqueue(m); }));
    ROS_INFO_STREAM("ekf_node: " << parameters_.sensors[i].name << " <- " << nh.resolveName(parameters_.sensors[i].topic));
  }
  if (parameters_.print_diagnostics)
  {
    diagnostics_.reset(
        new EkfDiagnostics(scheduler_, sensors_, transforms_, parameters_.sensor_timeout_s, chair_model_.get()));
  }
  odometry_publisher_ = nh.advertise<nav_msgs::Odometry>("odometry/filtered", 20);
  if (parameters_.publish_acceleration)
  {
    acceleration_publisher_ = nh.advertise<geometry_msgs::AccelWithCovarianceStamped>("accel/filtered", 20);
  }
  set_pose_subscriber_ = node_nh.subscribe("set_pose", 1, &EkfNode::onSetPoseTopic, this);
  set_pose_service_ = node_nh.advertiseService("set_pose", &EkfNode::onSetPose, this);
  toggle_service_ = node_nh.advertiseService("toggle", &EkfNode::onToggle, this);
  enable_service_ = node_nh.advertiseService("enable", &EkfNode::onEnable, this);
  // From the start, as robot_localization's listener: a transform published once and not latched
  // (a bag's /tf_static) would be missed by a listener made at the first lookup.
  transforms_.listen();
}

void EkfNode::enqueue(const filter::Measurement& measurement)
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

void EkfNode::spin()
{
  cycles_.spin();
}

void EkfNode::cycle(const ros::Time& now, const ros::Time& previous_cycle)
{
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
    publish(now);
  }
  if (chair_model_)
  {
    reportChairFallbacks(now);
  }
  if (diagnostics_)
  {
    diagnostics_->update();
  }
}

void EkfNode::onTimeJumpedBack(const ros::Time& now, const ros::Time& previous_cycle)
{
  const double jump_s = (previous_cycle - now).toSec();
  if (parameters_.reset_on_time_jump)
  {
    ROS_WARN_STREAM("ekf_node: time jumped back by " << jump_s << " s; resetting (reset_on_time_jump)");
    reset();
  }
  else
  {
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
  if (diagnostics_)
  {
    diagnostics_->clockJumpedBack(jump_s);
  }
}

void EkfNode::reportChairFallbacks(const ros::Time& now)
{
  const chair::ChairModelStatus status = chair_model_->status(now.toSec());
  const bool silent[3] = { status.imu_silent, status.odometry_silent, status.gps_silent };
  const char* what[3] = { chair_model_->options().prefer_gyro_yaw_rate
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
        ROS_INFO_STREAM("ekf_node: wheelchair model: " << (i == 0 ? "gyro" : i == 1 ? "wheel odometry" : "GPS")
                                                        << " back");
      }
    }
  }
}

void EkfNode::publish(const ros::Time& now)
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
    // Nothing new since the last cycle: do not repeat the same message.
    return;
  }
  last_published_revision_ = scheduler_.stateRevision();
  odometry_publisher_.publish(
      makeOdometry(state, covariance, stamp, parameters_.world_frame, parameters_.base_link_frame));
  if (parameters_.publish_acceleration)
  {
    acceleration_publisher_.publish(makeAcceleration(state, covariance, stamp, parameters_.base_link_frame));
  }
  // tf keeps one transform per stamp (Noetic warns of TF_REPEATED_DATA): a state corrected at the same time
  // (a late measurement) is published as odometry, its transform only once the time moves on.
  if (parameters_.publish_tf && stamp != last_transform_stamp_)
  {
    last_transform_stamp_ = stamp;
    publishTransform(state, stamp);
  }
}

void EkfNode::publishTransform(const filter::StateVector& state, const ros::Time& stamp)
{
  const ros::Time tf_stamp = stamp + ros::Duration(parameters_.transform_time_offset_s);
  const Eigen::Isometry3d world_from_base = statePose(state);
  if (parameters_.world_frame == parameters_.odom_frame)
  {
    const geometry_msgs::TransformStamped transform =
        makeTransform(world_from_base, tf_stamp, parameters_.odom_frame, parameters_.base_link_frame);
    transforms_.addOwn(transform);
    tf_broadcaster_.sendTransform(transform);
    return;
  }
  // world is map: publish map -> odom so that map -> odom -> base_link equals our estimate.
  Eigen::Isometry3d odom_from_base;
  if (!transforms_.lookup(parameters_.odom_frame, parameters_.base_link_frame, stamp, odom_from_base))
  {
    ROS_WARN_STREAM_THROTTLE(5.0, "ekf_node: no transform " << parameters_.base_link_frame << " -> "
                                                           << parameters_.odom_frame << ": "
                                                           << parameters_.map_frame << " -> "
                                                           << parameters_.odom_frame << " not published");
    return;
  }
  const geometry_msgs::TransformStamped transform = makeTransform(
      world_from_base * odom_from_base.inverse(), tf_stamp, parameters_.map_frame, parameters_.odom_frame);
  transforms_.addOwn(transform);
  tf_broadcaster_.sendTransform(transform);
}

void EkfNode::applyPose(const geometry_msgs::PoseWithCovarianceStamped& pose)
{
  Eigen::Isometry3d pose_frame;
  tf2::fromMsg(pose.pose.pose, pose_frame);
  Eigen::Isometry3d world_from_frame;
  const std::string frame = pose.header.frame_id.empty() ? parameters_.world_frame
                                                         : stripLeadingSlash(pose.header.frame_id);
  if (!transforms_.lookup(parameters_.world_frame, frame, pose.header.stamp, world_from_frame))
  {
    ROS_ERROR_STREAM("ekf_node: set_pose in frame '" << frame << "' cannot be brought into '"
                                                      << parameters_.world_frame << "'; ignored");
    return;
  }
  filter::StateVector state = filter::StateVector::Zero();
  state.head<6>() = poseVector(world_from_frame * pose_frame);
  filter::StateMatrix covariance = parameters_.initial_estimate_covariance;
  covariance.topLeftCorner<6, 6>() = rotateCovariance(
      Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(pose.pose.covariance.data()),
      world_from_frame.rotation());
  const double time_s = pose.header.stamp.isZero() ? ros::Time::now().toSec() : pose.header.stamp.toSec();
  for (auto& sensor : sensors_)
  {
    sensor->reset();
  }
  scheduler_.setState(state, covariance, time_s);
  ROS_INFO_STREAM("ekf_node: pose set to " << state.head<6>().transpose());
}

void EkfNode::onSetPoseTopic(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& pose)
{
  applyPose(*pose);
}

bool EkfNode::onSetPose(SetPose::Request& request, SetPose::Response&)
{
  applyPose(request.pose);
  return true;
}

bool EkfNode::onToggle(ToggleFilterProcessing::Request& request, ToggleFilterProcessing::Response& response)
{
  if (request.on != enabled_)
  {
    ROS_INFO_STREAM("ekf_node: filter processing " << (request.on ? "resumed" : "paused"));
  }
  enabled_ = request.on;
  response.status = true;
  return true;
}

bool EkfNode::onEnable(std_srvs::Empty::Request&, std_srvs::Empty::Response&)
{
  enabled_ = true;
  return true;
}

void EkfNode::reset()
{
  scheduler_.reset();
  transforms_.clear();
  for (auto& sensor : sensors_)
  {
    sensor->reset();
  }
}

int runEkfNode(int argc, char** argv)
{
  initRosWithNetworkThreadClock(argc, argv, "ekf_node");
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  EkfNodeParameters parameters;
  try
  {
    std::vector<std::string> ignored;
    parameters = loadEkfNodeParameters(private_nh, ignored);
    for (const std::string& message : ignored)
    {
      ROS_WARN_STREAM("ekf_node: " << message);
    }
  }
  catch (const ParameterError& error)
  {
    ROS_FATAL_STREAM("ekf_node: " << error.what());
    return 2;
  }
  if (parameters.sensors.empty())
  {
    ROS_WARN("ekf_node: no sensors configured (odom0, imu0, pose0, twist0, ...): nothing to fuse");
  }
  EkfNode node(nh, parameters);
  node.spin();
  return 0;
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
