// Everything ekf_node reads from the parameter server, with robot_localization's
// ekf_localization_node names and defaults, loaded and validated in one place.
#ifndef WHEELCHAIR_LOCALIZATION_ROS_EKF_PARAMETERS_H
#define WHEELCHAIR_LOCALIZATION_ROS_EKF_PARAMETERS_H

#include <limits>
#include <string>
#include <vector>

#include "wheelchair_localization/ros/cycle_loop.h"
#include "wheelchair_localization/ros/parameter_source.h"

#include "wheelchair_localization/chair/chair_model.h"
#include "wheelchair_localization/filter/ekf.h"
#include "wheelchair_localization/filter/fusion_scheduler.h"
#include "wheelchair_localization/filter/measurement.h"

namespace wheelchair_localization
{
namespace ros_interface
{

enum class SensorType
{
  kOdometry,  // nav_msgs/Odometry: pose and twist
  kImu,       // sensor_msgs/Imu: orientation, angular velocity, linear acceleration
  kPose,      // geometry_msgs/PoseWithCovarianceStamped
  kTwist,     // geometry_msgs/TwistWithCovarianceStamped
};

const char* sensorPrefix(SensorType type);

struct SensorParameters
{
  SensorType type = SensorType::kOdometry;
  std::string name;  // "odom0", "imu1", ...
  std::string topic;
  filter::UpdateVector update_vector{};
  bool differential = false;
  bool relative = false;
  int queue_size = 1;
  bool nodelay = false;
  double pose_rejection_threshold = std::numeric_limits<double>::max();
  double twist_rejection_threshold = std::numeric_limits<double>::max();
  double linear_acceleration_rejection_threshold = std::numeric_limits<double>::max();
  bool remove_gravitational_acceleration = false;
};

struct EkfNodeParameters
{
  double frequency_hz = 30.0;
  double sensor_timeout_s = 1.0 / 30.0;
  bool two_d_mode = false;
  double transform_time_offset_s = 0.0;
  double transform_timeout_s = 0.0;
  bool print_diagnostics = true;
  bool publish_tf = true;
  bool publish_acceleration = false;
  bool predict_to_current_time = false;
  bool disabled_at_startup = false;
  bool reset_on_time_jump = false;
  bool smooth_lagged_data = false;
  double history_length_s = 0.0;
  double gravitational_acceleration_mps2 = 9.80665;
  EventLoop event_loop = EventLoop::kNetworkThread;  // how the node runs (cycle_loop.h)

  std::string map_frame = "map";
  std::string odom_frame = "odom";
  std::string base_link_frame = "base_link";
  std::string world_frame = "odom";

  filter::ProcessNoiseModel process_noise;
  filter::StateMatrix initial_estimate_covariance;
  filter::StateVector initial_state;

  std::vector<SensorParameters> sensors;
  chair::ChairModelOptions chair_model;    // the wheelchair options (off by default)
  std::string chair_magnetic_field_topic;  // sensor_msgs/MagneticField for chair_model.magnetic_field_check

  filter::EkfOptions ekfOptions() const;
  filter::SchedulerOptions schedulerOptions() const;
};

// Loads and validates; throws ParameterError naming the first bad parameter.
// Parameters that exist but that this node does not use are returned in
// `ignored` with the reason, for the node to report once at start-up.
EkfNodeParameters loadEkfNodeParameters(const ParameterSource& source, std::vector<std::string>& ignored);

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_EKF_PARAMETERS_H
