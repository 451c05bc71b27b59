#include "wheelchair_localization/ros/sensor_subscriber.h"

#include <cmath>
#include <limits>

#include <tf2_eigen/tf2_eigen.h>

namespace wheelchair_localization
{
namespace ros_interface
{
using conversion::Matrix6d;
using conversion::PoseSensorState;
using conversion::poseVector;
using conversion::quaternionFromRpy;
using conversion::removeGravity;
using conversion::rotateCovariance;
using conversion::twistInBaseFrame;
using conversion::Vector6d;

namespace
{

using filter::kAngularVelocityOffset;
using filter::kLinearAccelerationOffset;
using filter::kLinearVelocityOffset;
using filter::kOrientationOffset;
using filter::kPositionOffset;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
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

// The update vector restricted to state elements [first, first + count).
filter::UpdateVector maskRange(const filter::UpdateVector& update_vector, int first, int count)
{
  filter::UpdateVector mask{};
  for (int i = first; i < first + count; ++i)
  {
    mask[i] = update_vector[i];
  }
  return mask;
}

}  // namespace

SensorSubscriber::SensorSubscriber(const SensorParameters& sensor, int sensor_id, const FrameNames& frames,
                                   double gravity_mps2, double transform_timeout_s, TransformLookup& transforms,
                                   const filter::Ekf& ekf, Sink sink)
  : sensor_(sensor)
  , sensor_id_(sensor_id)
  , frames_(frames)
  , gravity_mps2_(gravity_mps2)
  , transform_timeout_(transform_timeout_s)
  , transforms_(transforms)
  , ekf_(ekf)
  , sink_(std::move(sink))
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
  for (int i = first; i < first + count; ++i)
  {
    if (sensor_.update_vector[i])
    {
      return true;
    }
  }
  return false;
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
  Eigen::Quaterniond orientation;
  Eigen::Isometry3d pose_world = Eigen::Isometry3d::Identity();
  Matrix6d covariance = rotateCovariance(matrix6(pose.covariance), world_from_frame.rotation());
  if (orientationFromMessage(pose.pose.orientation, orientation))
  {
    Eigen::Isometry3d pose_frame;
    tf2::fromMsg(pose.pose, pose_frame);
    pose_world = world_from_frame * pose_frame;
  }
  else
  {
    covariance.setConstant(kNaN);
  }
  if (sensor_.differential)
  {
    Vector6d twist;
    Matrix6d twist_covariance;
    if (pose_state_.differentiate(time_s, pose_world, covariance, twist, twist_covariance))
    {
      // The pose flags select which twist elements the differences measure.
      filter::UpdateVector shifted{};
      for (int i = 0; i < 6; ++i)
      {
        shifted[kLinearVelocityOffset + i] = sensor_.update_vector[kPositionOffset + i];
      }
      sink_(filter::selectMeasurement(time_s, sensor_id_, kLinearVelocityOffset, twist, twist_covariance, shifted,
                                      sensor_.pose_rejection_threshold));
    }
    return;
  }
  if (sensor_.relative)
  {
    pose_world = pose_state_.makeRelative(pose_world);
  }
  sink_(filter::selectMeasurement(time_s, sensor_id_, kPositionOffset, poseVector(pose_world), covariance,
                                  sensor_.update_vector, sensor_.pose_rejection_threshold));
}

void SensorSubscriber::handleTwist(double time_s, const Eigen::Isometry3d& base_from_sensor,
                                   const geometry_msgs::TwistWithCovariance& twist)
{
  Vector6d twist_sensor;
  twist_sensor << twist.twist.linear.x, twist.twist.linear.y, twist.twist.linear.z, twist.twist.angular.x,
      twist.twist.angular.y, twist.twist.angular.z;
  Vector6d twist_base;
  Matrix6d covariance_base;
  twistInBaseFrame(base_from_sensor, twist_sensor, matrix6(twist.covariance), twist_base, covariance_base);
  sink_(filter::selectMeasurement(time_s, sensor_id_, kLinearVelocityOffset, twist_base, covariance_base,
                                  sensor_.update_vector, sensor_.twist_rejection_threshold));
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
  const Eigen::Matrix3d r = base_from_imu.rotation();
  const Eigen::Quaterniond base_from_imu_q(r);
  Eigen::Quaterniond world_from_imu;
  const bool orientation_valid =
      imuQuantityPresent(message.orientation_covariance) && orientationFromMessage(message.orientation, world_from_imu);

  if (wantsAny(kOrientationOffset, 3) && imuQuantityPresent(message.orientation_covariance))
  {
    Vector6d pose = Vector6d::Constant(kNaN);
    Matrix6d covariance = Matrix6d::Zero();
    if (orientation_valid)
    {
      // The sensor's world orientation, carried to base_link through the mount (REP-145).
      const Eigen::Quaterniond world_from_base = world_from_imu * base_from_imu_q.conjugate();
      pose = poseVector(Eigen::Isometry3d(world_from_base));
    }
    covariance.bottomRightCorner<3, 3>() = r * matrix3(message.orientation_covariance) * r.transpose();
    sink_(filter::selectMeasurement(time_s, sensor_id_, kPositionOffset, pose, covariance,
                                    maskRange(sensor_.update_vector, kOrientationOffset, 3),
                                    sensor_.pose_rejection_threshold));
  }

  if (wantsAny(kAngularVelocityOffset, 3) && imuQuantityPresent(message.angular_velocity_covariance))
  {
    Vector6d twist = Vector6d::Zero();
    Matrix6d covariance = Matrix6d::Zero();
    twist.tail<3>() =
        r * Eigen::Vector3d(message.angular_velocity.x, message.angular_velocity.y, message.angular_velocity.z);
    covariance.bottomRightCorner<3, 3>() = r * matrix3(message.angular_velocity_covariance) * r.transpose();
    sink_(filter::selectMeasurement(time_s, sensor_id_, kLinearVelocityOffset, twist, covariance,
                                    maskRange(sensor_.update_vector, kAngularVelocityOffset, 3),
                                    sensor_.twist_rejection_threshold));
  }

  if (wantsAny(kLinearAccelerationOffset, 3) && imuQuantityPresent(message.linear_acceleration_covariance))
  {
    Eigen::Vector3d acceleration(message.linear_acceleration.x, message.linear_acceleration.y,
                                 message.linear_acceleration.z);
    if (sensor_.remove_gravitational_acceleration)
    {
      // Without a usable orientation in the message, the filter's own attitude
      // (carried through the mount) says where "down" is.
      const Eigen::Quaterniond attitude =
          orientation_valid ? world_from_imu
                            : quaternionFromRpy(ekf_.state()(filter::kRoll), ekf_.state()(filter::kPitch),
                                                ekf_.state()(filter::kYaw)) *
                                  base_from_imu_q;
      acceleration = removeGravity(acceleration, attitude, gravity_mps2_);
    }
    const Eigen::Vector3d acceleration_base = r * acceleration;
    const Eigen::Matrix3d covariance = r * matrix3(message.linear_acceleration_covariance) * r.transpose();
    sink_(filter::selectMeasurement(time_s, sensor_id_, kLinearAccelerationOffset, acceleration_base, covariance,
                                    sensor_.update_vector, sensor_.linear_acceleration_rejection_threshold));
  }
  return true;
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
