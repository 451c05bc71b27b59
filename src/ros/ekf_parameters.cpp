#include "wheelchair_localization/ros/ekf_parameters.h"

#include "wheelchair_localization/ros/chair_model_parameters.h"

#include <algorithm>
#include <cmath>
#include <regex>
#include <set>
#include <utility>

#include <ros/param.h>

#include "wheelchair_localization/ros/parameter_reading.h"
#include "wheelchair_localization/ros/transform_lookup.h"

namespace wheelchair_localization
{
namespace ros_interface
{
namespace
{

constexpr double kInf = std::numeric_limits<double>::infinity();

// robot_localization's defaults (its template YAML) for the two covariances.
const double kDefaultProcessNoiseDiagonal[filter::kStateSize] = { 0.05, 0.05, 0.06, 0.03, 0.03, 0.06, 0.025, 0.025,
                                                                  0.04, 0.01, 0.01, 0.02, 0.01, 0.01, 0.015 };
constexpr double kDefaultInitialVariance = 1e-9;

// robot_localization parameters we know and deliberately do not implement.
const std::set<std::string> kUnsupported = {
  "use_control",
  "stamped_control",
  "control_timeout",
  "control_config",
  "acceleration_limits",
  "deceleration_limits",
  "acceleration_gains",
  "deceleration_gains",
  "debug",
  "debug_out_file",
  "permit_corrected_publication",
};

const std::set<std::string> kUnsupportedSensorSuffixes = { "_pose_use_child_frame" };

// Reads a 15x15 matrix given as 225 numbers (robot_localization's layout) or
// as 15 numbers (its diagonal); validates symmetry and non-negative variances.
bool readStateMatrix(const ParameterSource& source, const std::string& name, filter::StateMatrix& matrix)
{
  const std::vector<double> values = readDoubleList(source, name);
  constexpr int n = filter::kStateSize;
  if (values.empty())
  {
    return false;
  }
  if (values.size() == static_cast<std::size_t>(n))
  {
    matrix = filter::StateVector(Eigen::Map<const filter::StateVector>(values.data())).asDiagonal();
  }
  else if (values.size() == static_cast<std::size_t>(n * n))
  {
    matrix = Eigen::Map<const Eigen::Matrix<double, n, n, Eigen::RowMajor>>(values.data());
  }
  else
  {
    throw ParameterError(name, "has " + std::to_string(values.size()) +
                                   " elements, must have 225 (a 15x15 matrix, row-major) or 15 (its diagonal)");
  }
  for (int i = 0; i < n; ++i)
  {
    if (matrix(i, i) < 0.0)
    {
      throw ParameterError(
          name, "has a negative variance on diagonal element " + std::to_string(i) + "; variances must be >= 0");
    }
  }
  if ((matrix - matrix.transpose()).cwiseAbs().maxCoeff() > 1e-9 * std::max(1.0, matrix.cwiseAbs().maxCoeff()))
  {
    throw ParameterError(name, "is not symmetric");
  }
  return true;
}

void readSensor(const ParameterSource& source, SensorType type, int index, SensorParameters& sensor)
{
  sensor.type = type;
  sensor.name = std::string(sensorPrefix(type)) + std::to_string(index);
  const std::string& n = sensor.name;
  sensor.topic = readString(source, n, sensor.topic);
  if (sensor.topic.empty())
  {
    throw ParameterError(n, "must name a topic");
  }
  const std::vector<bool> config = readBoolList(source, n + "_config");
  if (config.size() != static_cast<std::size_t>(filter::kStateSize))
  {
    throw ParameterError(n + "_config", "has " + std::to_string(config.size()) +
                                            " elements, must have 15 booleans (x y z roll pitch yaw vx vy vz "
                                            "vroll vpitch vyaw ax ay az)");
  }
  for (int i = 0; i < filter::kStateSize; ++i)
  {
    sensor.update_vector[i] = config[i];
  }
  sensor.differential = readBool(source, n + "_differential", sensor.differential);
  sensor.relative = readBool(source, n + "_relative", sensor.relative);
  sensor.queue_size = readInt(source, n + "_queue_size", sensor.queue_size, 1, 100000);
  sensor.nodelay = readBool(source, n + "_nodelay", sensor.nodelay);
  const double max = std::numeric_limits<double>::max();
  sensor.pose_rejection_threshold =
      readDouble(source, n + "_pose_rejection_threshold", sensor.pose_rejection_threshold, 0.0, max);
  sensor.twist_rejection_threshold =
      readDouble(source, n + "_twist_rejection_threshold", sensor.twist_rejection_threshold, 0.0, max);
  sensor.linear_acceleration_rejection_threshold = readDouble(source, n + "_linear_acceleration_rejection_threshold",
                                                              sensor.linear_acceleration_rejection_threshold, 0.0, max);
  sensor.remove_gravitational_acceleration =
      readBool(source, n + "_remove_gravitational_acceleration", sensor.remove_gravitational_acceleration);
  if (sensor.differential && sensor.relative)
  {
    throw ParameterError(n + "_differential", "and " + n + "_relative cannot both be true");
  }
}

// Reports the parameters under our namespace that the loader did not read.
void findIgnored(const RecordingParameterSource& source, const EkfNodeParameters& params,
                 std::vector<std::string>& ignored)
{
  std::set<std::string> sensors_loaded;
  for (const SensorParameters& s : params.sensors)
  {
    sensors_loaded.insert(s.name);
  }
  const std::regex sensor_pattern("^(odom|imu|pose|twist)([0-9]+)(.*)$");
  for (const std::string& name : source.names())
  {
    if (name.find('/') != std::string::npos || source.asked(name))
    {
      continue;
    }
    std::smatch match;
    if (kUnsupported.count(name) > 0)
    {
      ignored.push_back(name + ": a robot_localization parameter ekf_node does not support yet; ignored");
    }
    else if (std::regex_match(name, match, sensor_pattern))
    {
      const std::string sensor = match[1].str() + match[2].str();
      if (kUnsupportedSensorSuffixes.count(match[3].str()) > 0)
      {
        ignored.push_back(name + ": a robot_localization parameter ekf_node does not support yet; ignored");
      }
      else if (sensors_loaded.count(sensor) > 0)
      {
        ignored.push_back(name + ": not a parameter of ekf_node; ignored");
      }
      else
      {
        ignored.push_back(name + ": sensor numbering must be contiguous from 0 (as in robot_localization); " + sensor +
                          " is not loaded");
      }
    }
    else
    {
      ignored.push_back(name + ": not a parameter of ekf_node; ignored");
    }
  }
}

}  // namespace

const char* sensorPrefix(SensorType type)
{
  switch (type)
  {
    case SensorType::kOdometry:
      return "odom";
    case SensorType::kImu:
      return "imu";
    case SensorType::kPose:
      return "pose";
    case SensorType::kTwist:
      return "twist";
  }
  return "unknown";
}

filter::EkfOptions EkfNodeParameters::ekfOptions() const
{
  filter::EkfOptions options;
  options.process_noise = process_noise;
  options.initial_state = initial_state;
  options.initial_covariance = initial_estimate_covariance;
  options.two_d_mode = two_d_mode;
  options.bias_states = chair::biasStateOptions(chair_model);
  return options;
}

filter::SchedulerOptions EkfNodeParameters::schedulerOptions() const
{
  filter::SchedulerOptions options;
  options.sensor_timeout_s = sensor_timeout_s;
  options.smooth_lagged_data = smooth_lagged_data;
  options.history_length_s = history_length_s;
  if (chair_model.gps.gps_bias_estimation)
  {
    options.late_measurement_limit_s = chair_model.gps_latency_limit_s;
  }
  if (chair_model.any())
  {
    options.late_measurement_limit_s = std::max(
        { options.late_measurement_limit_s, chair_model.odometry_latency_limit_s, chair_model.imu_latency_limit_s });
  }
  return options;
}

EkfNodeParameters loadEkfNodeParameters(const ParameterSource& all, std::vector<std::string>& ignored)
{
  const RecordingParameterSource source(all);
  EkfNodeParameters p;
  p.frequency_hz = readDouble(source, "frequency", p.frequency_hz, 1e-3, 10000.0);
  p.sensor_timeout_s = readDouble(source, "sensor_timeout", 1.0 / p.frequency_hz, 0.0, kInf);
  p.two_d_mode = readBool(source, "two_d_mode", p.two_d_mode);
  p.transform_time_offset_s = readDouble(source, "transform_time_offset", p.transform_time_offset_s, -kInf, kInf);
  p.transform_timeout_s = readDouble(source, "transform_timeout", p.transform_timeout_s, 0.0, kInf);
  p.print_diagnostics = readBool(source, "print_diagnostics", p.print_diagnostics);
  p.publish_tf = readBool(source, "publish_tf", p.publish_tf);
  p.publish_acceleration = readBool(source, "publish_acceleration", p.publish_acceleration);
  p.predict_to_current_time = readBool(source, "predict_to_current_time", p.predict_to_current_time);
  p.disabled_at_startup = readBool(source, "disabled_at_startup", p.disabled_at_startup);
  p.reset_on_time_jump = readBool(source, "reset_on_time_jump", p.reset_on_time_jump);
  p.smooth_lagged_data = readBool(source, "smooth_lagged_data", p.smooth_lagged_data);
  p.history_length_s = readDouble(source, "history_length", p.history_length_s, 0.0, 3600.0);
  p.gravitational_acceleration_mps2 =
      readDouble(source, "gravitational_acceleration", p.gravitational_acceleration_mps2, 0.0, 100.0);
  p.event_loop = readEventLoop(source, "event_loop", p.event_loop);

  p.map_frame = readString(source, "map_frame", p.map_frame);
  p.odom_frame = readString(source, "odom_frame", p.odom_frame);
  p.base_link_frame = readString(source, "base_link_frame", p.base_link_frame);
  p.world_frame = readString(source, "world_frame", p.odom_frame);
  const std::pair<const char*, const std::string*> frames[] = { { "map_frame", &p.map_frame },
                                                                { "odom_frame", &p.odom_frame },
                                                                { "base_link_frame", &p.base_link_frame },
                                                                { "world_frame", &p.world_frame } };
  for (const auto& frame : frames)
  {
    if (frame.second->empty())
    {
      throw ParameterError(frame.first, "must not be empty");
    }
  }
  if (p.map_frame == p.odom_frame || p.odom_frame == p.base_link_frame || p.map_frame == p.base_link_frame)
  {
    throw ParameterError("map_frame", "odom_frame and base_link_frame must all differ (REP-105)");
  }
  if (p.world_frame != p.map_frame && p.world_frame != p.odom_frame)
  {
    throw ParameterError("world_frame", "is '" + p.world_frame + "', must equal map_frame ('" + p.map_frame +
                                            "') or odom_frame ('" + p.odom_frame + "')");
  }

  p.process_noise.covariance_per_s =
      filter::StateVector(Eigen::Map<const filter::StateVector>(kDefaultProcessNoiseDiagonal)).asDiagonal();
  readStateMatrix(source, "process_noise_covariance", p.process_noise.covariance_per_s);
  p.process_noise.use_dynamic = readBool(source, "use_dynamic_process_noise", p.process_noise.use_dynamic);
  p.process_noise.dynamic_covariance_per_s = p.process_noise.covariance_per_s;
  readStateMatrix(source, "dynamic_process_noise_covariance", p.process_noise.dynamic_covariance_per_s);
  p.initial_estimate_covariance = filter::StateMatrix::Identity() * kDefaultInitialVariance;
  readStateMatrix(source, "initial_estimate_covariance", p.initial_estimate_covariance);

  p.initial_state.setZero();
  const std::vector<double> initial_state = readDoubleList(source, "initial_state");
  if (!initial_state.empty())
  {
    if (initial_state.size() != static_cast<std::size_t>(filter::kStateSize))
    {
      throw ParameterError("initial_state",
                           "has " + std::to_string(initial_state.size()) + " elements, must have 15 (the full state)");
    }
    p.initial_state = Eigen::Map<const filter::StateVector>(initial_state.data());
  }

  for (SensorType type : { SensorType::kOdometry, SensorType::kImu, SensorType::kPose, SensorType::kTwist })
  {
    for (int index = 0; source.has(std::string(sensorPrefix(type)) + std::to_string(index)); ++index)
    {
      SensorParameters sensor;
      readSensor(source, type, index, sensor);
      p.sensors.push_back(sensor);
    }
  }
  p.chair_model = loadChairModelOptions(source, p.sensors, p.smooth_lagged_data);
  p.chair_magnetic_field_topic = readString(source, "chair_magnetic_field_topic", p.chair_magnetic_field_topic);
  findIgnored(source, p, ignored);
  return p;
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
