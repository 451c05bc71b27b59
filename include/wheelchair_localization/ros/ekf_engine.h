// What ekf_node computes, without its connections: the sensors' message
// conversion, the scheduler and filter, the wheelchair model, and each cycle's
// outputs (odometry, acceleration, the transform). EkfNode feeds it from
// subscriptions and publishes what it returns; the offline runner feeds it from
// a bag and writes what it returns, so both produce the same messages for the
// same inputs in the same order and the same ROS time (ros::Time::now()).
#ifndef WHEELCHAIR_LOCALIZATION_ROS_EKF_ENGINE_H
#define WHEELCHAIR_LOCALIZATION_ROS_EKF_ENGINE_H

#include <memory>
#include <vector>

#include <geometry_msgs/AccelWithCovarianceStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/MagneticField.h>

#include "wheelchair_localization/chair/chair_model.h"
#include "wheelchair_localization/filter/fusion_scheduler.h"
#include "wheelchair_localization/ros/ekf_parameters.h"
#include "wheelchair_localization/ros/sensor_subscriber.h"
#include "wheelchair_localization/ros/transform_lookup.h"

namespace wheelchair_localization
{
namespace ros_interface
{

// What one cycle produced (each part only when its flag is set).
struct CycleOutput
{
  bool has_odometry = false;
  nav_msgs::Odometry odometry;
  bool has_acceleration = false;
  geometry_msgs::AccelWithCovarianceStamped acceleration;
  bool has_transform = false;
  geometry_msgs::TransformStamped transform;
};

class EkfEngine
{
public:
  // transforms: the tf buffer, where nodes of one process share one (null: the engine's own).
  explicit EkfEngine(const EkfNodeParameters& parameters, std::shared_ptr<TransformLookup> transforms = nullptr);

  const EkfNodeParameters& parameters() const { return parameters_; }
  std::vector<std::unique_ptr<SensorSubscriber>>& sensors() { return sensors_; }
  TransformLookup& transforms() { return *transforms_; }
  const filter::FusionScheduler& scheduler() const { return scheduler_; }
  chair::ChairModel* chairModel() { return chair_model_.get(); }
  const chair::ChairModel* chairModel() const { return chair_model_.get(); }

  // One filter cycle at ROS time `now` (previous_cycle: zero before the first; later than now after
  // the clock jumped back).
  void cycle(const ros::Time& now, const ros::Time& previous_cycle, CycleOutput& output);
  // set_pose (topic or service); false, having changed nothing, when its frame cannot be brought into
  // the world frame.
  bool applyPose(const geometry_msgs::PoseWithCovarianceStamped& pose);
  // A magnetometer sample (chair_magnetic_field_topic) for the wheelchair model's field check.
  void onMagneticField(const sensor_msgs::MagneticField& field);
  bool enabled() const { return enabled_; }
  void setEnabled(bool enabled) { enabled_ = enabled; }

private:
  void enqueue(const filter::Measurement& measurement);
  void onTimeJumpedBack(const ros::Time& now, const ros::Time& previous_cycle);
  void reportChairFallbacks(const ros::Time& now);
  void makeOutput(const ros::Time& now, CycleOutput& output);
  bool makeTransform(const filter::StateVector& state, const ros::Time& stamp,
                     geometry_msgs::TransformStamped& transform);
  void reset();

  EkfNodeParameters parameters_;
  filter::FusionScheduler scheduler_;
  std::unique_ptr<chair::ChairModel> chair_model_;  // only when a wheelchair option is on
  std::shared_ptr<TransformLookup> transforms_;     // shared by the nodes of one process (filter_host)
  std::vector<std::unique_ptr<SensorSubscriber>> sensors_;
  bool enabled_ = true;
  std::uint64_t last_published_revision_ = ~std::uint64_t(0);
  ros::Time last_transform_stamp_;
  bool chair_fallback_active_[3] = { false, false, false };  // IMU, wheel odometry, GPS silent
};

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_EKF_ENGINE_H
