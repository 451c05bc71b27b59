#include "wheelchair_localization/ros/sensor_subscriber.h"

#include <cmath>
#include <limits>

#include <tf2_eigen/tf2_eigen.h>

namespace wheelchair_localization
{
namespace ros_interface
{
using conversion::Matrix6d;
using conversion::quaternionFromRpy;

namespace
{

using filter::kLinearVelocityOffset;
using filter::kPositionOffset;

// A sensor's drops for a missing transform are logged at most this often (wall time).
constexpr double kDropWarningInterval_s = 5.0;
// A sensor stuck without its transform keeps at most this many messages waiting (a second at 1 kHz).
constexpr std::size_t kMaxWaitingMessages = 1000;

// sensor_msgs/Imu marks an absent quantity with -1 in its covariance's first element.
bool imuQuantityPresent(const boost::array<double, 9>& covariance)
{
  return covariance[0] != -1.0;
}

Eigen::Matrix3d matrix3(const boost::array<double, 9>& values)
{
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(values.data());
}

Matrix6d matrix6(const boost::array<double, 36>& values)
{
  return Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(values.data());
}

// A quaternion that cannot be an orientation becomes NaN, so the filter
// rejects (and counts) the measurement instead of fusing garbage.
bool orientationFromMessage(const geometry_msgs::Quaternion& q, Eigen::Quaterniond& out)
{
  out = Eigen::Quaterniond(q.w, q.x, q.y, q.z);
  const double norm = out.norm();
  if (!std::isfinite(norm) || norm < 1e-6)
  {
    return false;
  }
  out.normalize();
  return true;
}

conversion::SensorConversionOptions conversionOptions(const SensorParameters& sensor, int sensor_id,
                                                      double gravity_mps2)
{
  conversion::SensorConversionOptions options;
  options.sensor_id = sensor_id;
  options.update_vector = sensor.update_vector;
  options.differential = sensor.differential;
  options.relative = sensor.relative;
  options.pose_rejection_threshold = sensor.pose_rejection_threshold;
  options.twist_rejection_threshold = sensor.twist_rejection_threshold;
  options.linear_acceleration_rejection_threshold = sensor.linear_acceleration_rejection_threshold;
  options.remove_gravitational_acceleration = sensor.remove_gravitational_acceleration;
  options.gravity_mps2 = gravity_mps2;
  return options;
}

}  // namespace

SensorSubscriber::SensorSubscriber(const SensorParameters& sensor, int sensor_id, const FrameNames& frames,
                                   double gravity_mps2, double transform_timeout_s, TransformLookup& transforms,
                                   const filter::Ekf& ekf, Sink sink)
  : sensor_(sensor)
  , frames_(frames)
  , transform_timeout_(transform_timeout_s)
  , transforms_(transforms)
  , ekf_(ekf)
  , sink_(std::move(sink))
  , options_(conversionOptions(sensor, sensor_id, gravity_mps2))
{}

ros::Subscriber SensorSubscriber::subscribe(ros::NodeHandle& nh)
{
  ros::TransportHints hints;
  if (sensor_.nodelay)
  {
    hints = hints.tcpNoDelay();
  }
  const uint32_t queue = static_cast<uint32_t>(sensor_.queue_size);
  switch (sensor_.type)
  {
    case SensorType::kOdometry:
      return nh.subscribe(sensor_.topic, queue, &SensorSubscriber::onOdometry, this, hints);
    case SensorType::kImu:
      return nh.subscribe(sensor_.topic, queue, &SensorSubscriber::onImu, this, hints);
    case SensorType::kPose:
      return nh.subscribe(sensor_.topic, queue, &SensorSubscriber::onPose, this, hints);
    case SensorType::kTwist:
      break;
  }
  return nh.subscribe(sensor_.topic, queue, &SensorSubscriber::onTwist, this, hints);
}

double SensorSubscriber::secondsSinceLastMessage(const ros::Time& now) const
{
  return last_message_time_.isZero() ? std::numeric_limits<double>::infinity() : (now - last_message_time_).toSec();
}

bool SensorSubscriber::wantsAny(int first, int count) const
{
  return options_.wantsAny(first, count);
}

double SensorSubscriber::stampSeconds(const ros::Time& stamp)
{
  ++messages_;
  last_message_time_ = ros::Time::now();
  // An unstamped message is taken as "now", as robot_localization does.
  return stamp.isZero() ? last_message_time_.toSec() : stamp.toSec();
}

bool SensorSubscriber::lookup(const std::string& target, const std::string& frame_id, const ros::Time& stamp,
                              Eigen::Isometry3d& target_from_source)
{
  const std::string source = stripLeadingSlash(frame_id);
  if (transforms_.lookup(target, source, stamp, target_from_source))
  {
    return true;
  }
  missing_transform_ = source + " -> " + target;
  return false;
}

template <typename F>
void SensorSubscriber::convertOrWait(F convert)
{
  if (waiting_.empty() && convert())
  {
    return;
  }
  if (waiting_.size() >= kMaxWaitingMessages)
  {
    dropWaiting(last_message_time_);  // the oldest gives way
  }
  waiting_.push_back(Waiting{ last_message_time_, Conversion(std::move(convert)) });
}

void SensorSubscriber::retryWaiting(const ros::Time& now)
{
  // Every waiting message arrived before this cycle and is tried again here (a transform that came in
  // the same moment is found now); one still without its transform is dropped once it has waited out
  // transform_timeout.
  while (!waiting_.empty())
  {
    Waiting& oldest = waiting_.front();
    if (oldest.convert())
    {
      waiting_.pop_front();
      continue;
    }
    const bool expired = now - oldest.received > transform_timeout_ || now < oldest.received;
    if (!expired)
    {
      return;  // the later ones wait behind it
    }
    dropWaiting(now);
  }
}

void SensorSubscriber::dropWaiting(const ros::Time& now)
{
  const double waited_s = (now - waiting_.front().received).toSec();
  waiting_.pop_front();
  ++dropped_no_transform_;
  const ros::WallTime wall_now = ros::WallTime::now();
  if (last_drop_warning_.isZero() || (wall_now - last_drop_warning_).toSec() >= kDropWarningInterval_s)
  {
    last_drop_warning_ = wall_now;
    ROS_WARN_STREAM("ekf_node: " << sensor_.name << " (" << sensor_.topic << "): no transform " << missing_transform_
                                 << " after waiting " << waited_s << " s (transform_timeout "
                                 << transform_timeout_.toSec() << " s): measurement dropped (" << dropped_no_transform_
                                 << " so far)");
  }
}

void SensorSubscriber::onOdometry(const nav_msgs::Odometry::ConstPtr& message)
{
  const double time_s = stampSeconds(message->header.stamp);
  convertOrWait([this, message, time_s]() { return convertOdometry(*message, time_s); });
}

bool SensorSubscriber::convertOdometry(const nav_msgs::Odometry& message, double time_s)
{
  // Both transforms first, so that a message is converted whole or not at all.
  const bool pose = wantsAny(kPositionOffset, 6), twist = wantsAny(kLinearVelocityOffset, 6);
  Eigen::Isometry3d world_from_frame, base_from_child;
  if ((pose && !lookup(frames_.world, message.header.frame_id, message.header.stamp, world_from_frame)) ||
      (twist && !lookup(frames_.base_link, message.child_frame_id, message.header.stamp, base_from_child)))
  {
    return false;
  }
  if (pose)
  {
    handlePose(time_s, world_from_frame, message.pose);
  }
  if (twist)
  {
    handleTwist(time_s, base_from_child, message.twist);
  }
  return true;
}

template <typename Use>
bool SensorSubscriber::withTransform(const std::string& target, const std_msgs::Header& header, Use use)
{
  Eigen::Isometry3d target_from_frame;
  if (!lookup(target, header.frame_id, header.stamp, target_from_frame))
  {
    return false;
  }
  use(target_from_frame);
  return true;
}

void SensorSubscriber::onPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& message)
{
  const double time_s = stampSeconds(message->header.stamp);
  convertOrWait([this, message, time_s]() {
    return !wantsAny(kPositionOffset, 6) ||
           withTransform(frames_.world, message->header, [&](const Eigen::Isometry3d& world_from_frame) {
             handlePose(time_s, world_from_frame, message->pose);
           });
  });
}

void SensorSubscriber::onTwist(const geometry_msgs::TwistWithCovarianceStamped::ConstPtr& message)
{
  const double time_s = stampSeconds(message->header.stamp);
  convertOrWait([this, message, time_s]() {
    return !wantsAny(kLinearVelocityOffset, 6) ||
           withTransform(frames_.base_link, message->header, [&](const Eigen::Isometry3d& base_from_sensor) {
             handleTwist(time_s, base_from_sensor, message->twist);
           });
  });
}

void SensorSubscriber::handlePose(double time_s, const Eigen::Isometry3d& world_from_frame,
                                  const geometry_msgs::PoseWithCovariance& pose)
{
  conversion::PoseReading reading;
  Eigen::Quaterniond orientation;
  reading.valid = orientationFromMessage(pose.pose.orientation, orientation);
  if (reading.valid)
  {
    tf2::fromMsg(pose.pose, reading.pose);
  }
  reading.covariance = matrix6(pose.covariance);
  conversion::poseMeasurements(time_s, reading, world_from_frame, options_, pose_state_, sink_);
}

void SensorSubscriber::handleTwist(double time_s, const Eigen::Isometry3d& base_from_sensor,
                                   const geometry_msgs::TwistWithCovariance& twist)
{
  conversion::TwistReading reading;
  reading.twist << twist.twist.linear.x, twist.twist.linear.y, twist.twist.linear.z, twist.twist.angular.x,
      twist.twist.angular.y, twist.twist.angular.z;
  reading.covariance = matrix6(twist.covariance);
  conversion::twistMeasurements(time_s, reading, base_from_sensor, options_, sink_);
}

void SensorSubscriber::onImu(const sensor_msgs::Imu::ConstPtr& message)
{
  const double time_s = stampSeconds(message->header.stamp);
  convertOrWait([this, message, time_s]() { return convertImu(*message, time_s); });
}

bool SensorSubscriber::convertImu(const sensor_msgs::Imu& message, double time_s)
{
  Eigen::Isometry3d base_from_imu;
  if (!lookup(frames_.base_link, message.header.frame_id, message.header.stamp, base_from_imu))
  {
    return false;
  }
  conversion::ImuReading reading;
  reading.orientation_present = imuQuantityPresent(message.orientation_covariance);
  reading.orientation_valid =
      reading.orientation_present && orientationFromMessage(message.orientation, reading.world_from_imu);
  reading.orientation_covariance = matrix3(message.orientation_covariance);
  reading.angular_velocity_present = imuQuantityPresent(message.angular_velocity_covariance);
  reading.angular_velocity_radps << message.angular_velocity.x, message.angular_velocity.y, message.angular_velocity.z;
  reading.angular_velocity_covariance = matrix3(message.angular_velocity_covariance);
  reading.linear_acceleration_present = imuQuantityPresent(message.linear_acceleration_covariance);
  reading.linear_acceleration_mps2 << message.linear_acceleration.x, message.linear_acceleration.y,
      message.linear_acceleration.z;
  reading.linear_acceleration_covariance = matrix3(message.linear_acceleration_covariance);
  // The filter's attitude is wanted only to remove gravity from a message without a usable orientation.
  Eigen::Quaterniond filter_attitude = Eigen::Quaterniond::Identity();
  if (options_.remove_gravitational_acceleration && !reading.orientation_valid)
  {
    const filter::StateVector& state = ekf_.state();
    filter_attitude = quaternionFromRpy(state(filter::kRoll), state(filter::kPitch), state(filter::kYaw));
  }
  conversion::imuMeasurements(time_s, reading, base_from_imu, filter_attitude, options_, sink_);
  return true;
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
