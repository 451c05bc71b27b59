#include "wheelchair_localization/ros/ekf_diagnostics.h"

#include <algorithm>
#include <string>

namespace wheelchair_localization
{
namespace ros_interface
{
namespace
{

// A sensor silent for this long (or for the filter's sensor_timeout, if longer) is reported stale.
constexpr double kMinSilenceWarning_s = 1.0;

std::uint64_t totalRejected(const filter::SensorCounters& c)
{
  return c.rejected_invalid + c.rejected_by_gate + c.rejected_numerical + c.rejected_out_of_order +
         c.rejected_before_set_pose + c.rejected_from_before_clock_jump;
}

}  // namespace

EkfDiagnostics::EkfDiagnostics(const filter::FusionScheduler& scheduler,
                               const std::vector<std::unique_ptr<SensorSubscriber>>& sensors,
                               const TransformLookup& transforms, double sensor_timeout_s,
                               const chair::ChairModel* chair_model, const ros::NodeHandle& private_nh,
                               const std::string& event_loop)
  : scheduler_(scheduler)
  , sensors_(sensors)
  , transforms_(transforms)
  , chair_model_(chair_model)
  , silence_warning_s_(std::max(kMinSilenceWarning_s, sensor_timeout_s))
  , event_loop_(event_loop)
  , updater_(ros::NodeHandle(), private_nh, private_nh.getNamespace())
  , rejected_at_last_report_(sensors.size(), 0)
  , no_transform_at_last_report_(sensors.size(), 0)
{
  updater_.setHardwareID("none");
  updater_.add("filter", this, &EkfDiagnostics::filterStatus);
  for (std::size_t i = 0; i < sensors_.size(); ++i)
  {
    updater_.add("sensor " + sensors_[i]->parameters().name + " (" + sensors_[i]->parameters().topic + ")",
                 [this, i](diagnostic_updater::DiagnosticStatusWrapper& status) { sensorStatus(i, status); });
  }
  if (chair_model_ != nullptr)
  {
    updater_.add("wheelchair model", this, &EkfDiagnostics::chairModelStatus);
  }
}

void EkfDiagnostics::clockJumpedBack(double jump_s)
{
  ++time_jumps_;
  last_time_jump_s_ = jump_s;
  updater_.force_update();
}

void EkfDiagnostics::chairModelStatus(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  const chair::ChairModelStatus s = chair_model_->status(ros::Time::now().toSec());
  const chair::ChairModelOptions& options = chair_model_->options();
  std::string degraded;
  if (s.imu_silent)
  {
    degraded += options.wheels.prefer_gyro_yaw_rate ? "IMU silent: wheel yaw rate fused; " : "IMU silent; ";
  }
  if (s.odometry_silent)
  {
    degraded += "wheel odometry silent: zero-velocity updates paused, IMU keeps the heading; ";
  }
  if (s.gps_silent)
  {
    degraded += "GPS silent: position from wheels and IMU; ";
  }
  if (s.compass_disturbed)
  {
    degraded += "compass disturbed: absolute yaw not fused; ";
  }
  if (!degraded.empty())
  {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, degraded.substr(0, degraded.size() - 2));
  }
  else
  {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, s.stationary ? "still" : "moving");
  }
  status.add("IMU silent", s.imu_silent);
  status.add("wheel odometry silent", s.odometry_silent);
  status.add("GPS silent", s.gps_silent);
  status.add("wheel yaw rates fused while the gyro was silent", s.wheel_yaw_rates_fused_for_silent_imu);
  status.add("zero-velocity updates", s.zero_velocity_updates);
  status.add("still gyro rates averaged", s.still_gyro_samples_averaged);
  status.add("still gyro rates dropped (the chair moved off)", s.still_gyro_samples_dropped);
  status.add("still gyro noise std (rad/s)", s.still_gyro_noise_std_radps);
  status.add("gyro bias x (rad/s)", s.gyro_bias_radps[0]);
  status.add("gyro bias y (rad/s)", s.gyro_bias_radps[1]);
  status.add("gyro bias z (rad/s)", s.gyro_bias_radps[2]);
  status.add("gyro bias z std (rad/s)", s.gyro_bias_std_radps[2]);
  status.add("compass disturbances", s.compass_disturbances);
  if (s.magnetic_field_samples > 0)
  {
    status.add("magnetic field disturbed", s.magnetic_field_disturbed);
    status.add("magnetic field disturbances", s.magnetic_field_disturbances);
  }
  status.add("yaw samples skipped", s.yaw_samples_skipped);
  status.add("compass samples repeating a stamp (not fused)", s.compass_repeats_skipped);
  status.add("gyro gaps (compass window restarted)", s.gyro_gaps);
  status.add("GPS bias x (m)", s.gps_bias_m[0]);
  status.add("GPS bias y (m)", s.gps_bias_m[1]);
  status.add("GPS bias std x, y (m)", std::to_string(s.gps_bias_std_m[0]) + ", " + std::to_string(s.gps_bias_std_m[1]));
  status.add("GPS fixes gated", s.gps_fixes_gated);
  status.add("GPS fixes held as multipath jumps", s.gps_fixes_held_as_jumps);
  status.add("late GPS fixes moved to the state time", s.gps_fixes_restated);
  status.add("late wheel speeds fused at the state time", s.odometry_restated);
  status.add("late IMU samples moved to the state time", s.imu_restated);
  status.add("odometry scale", s.odometry_scale);
  status.add("odometry scale std", s.odometry_scale_std);
  status.add("odometry yaw-rate scale", s.odometry_yaw_rate_scale);
  status.add("compass offset (rad)", s.compass_offset_rad);
  status.add("compass offset std (rad)", s.compass_offset_std_rad);
  status.add("GPS ground speeds fused", s.ground_speeds_fused);
  status.add("GPS Doppler noise in use (m/s)", s.doppler_std_mps);
  status.add("GPS error wander sigma in use (m)", s.gps_bias_process_std_m);
}

void EkfDiagnostics::filterStatus(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  const filter::Ekf& ekf = scheduler_.filter();
  if (!ekf.isInitialized())
  {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "waiting for a first measurement");
  }
  else
  {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "fusing");
  }
  status.add("event loop", event_loop_);
  status.add("state time (s)", scheduler_.stateTime());
  status.add("predictions", ekf.counters().predictions);
  status.add("fused", ekf.counters().fused);
  status.add("timeout predictions", scheduler_.timeoutPredictions());
  status.add("rewinds for lagged data", scheduler_.rewinds());
  status.add("covariance repairs", ekf.counters().covariance_repairs);
  status.add("queued measurements", scheduler_.queuedCount());
  status.add("late measurements beyond the history", scheduler_.rewindsBeyondHistory());
  status.add("clock jumps back", time_jumps_);
  status.add("tf: own broadcasts not received again", transforms_.ownMessagesSkipped());
  status.add("tf: lookups without a transform", transforms_.failures());
  status.add("last clock jump back (s)", last_time_jump_s_);
}

void EkfDiagnostics::sensorStatus(std::size_t index, diagnostic_updater::DiagnosticStatusWrapper& status)
{
  const SensorSubscriber& sensor = *sensors_[index];
  const auto& all = scheduler_.sensorCounters();
  const filter::SensorCounters counters = index < all.size() ? all[index] : filter::SensorCounters();
  const double silence_s = sensor.secondsSinceLastMessage(ros::Time::now());
  const std::uint64_t rejected = totalRejected(counters);
  const std::uint64_t no_transform = sensor.dropped_no_transform();
  if (sensor.messages() == 0)
  {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no messages yet");
  }
  else if (silence_s > silence_warning_s_)
  {
    status.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "silent for %.1f s (timed out)", silence_s);
  }
  else if (no_transform > no_transform_at_last_report_[index])
  {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   "measurements dropped since last report: no transform " + sensor.missingTransform());
  }
  else if (rejected > rejected_at_last_report_[index])
  {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "measurements rejected since last report");
  }
  else
  {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "fusing");
  }
  rejected_at_last_report_[index] = rejected;
  no_transform_at_last_report_[index] = no_transform;
  status.add("messages", sensor.messages());
  status.add("seconds since last message", silence_s);
  status.add("measurements queued", counters.received);
  status.add("fused", counters.fused);
  status.add("rejected: invalid (NaN/Inf, bad covariance)", counters.rejected_invalid);
  status.add("rejected: Mahalanobis gate", counters.rejected_by_gate);
  status.add("rejected: numerical", counters.rejected_numerical);
  status.add("rejected: older than this sensor's previous message", counters.rejected_out_of_order);
  status.add("rejected: older than the last set_pose", counters.rejected_before_set_pose);
  status.add("rejected: stamped before the clock jumped back", counters.rejected_from_before_clock_jump);
  status.add("older than the filter state: corrected without prediction", counters.corrected_late);
  status.add("dropped: no transform", no_transform);
  status.add("waiting for a transform", sensor.waitingForTransform());
  if (no_transform > 0)
  {
    status.add("missing transform", sensor.missingTransform());
  }
  status.add("dropped by the wheelchair model", counters.dropped_by_model);
  status.add("last NIS", counters.last_nis);
  status.add("mean NIS", counters.nis_count > 0 ? counters.nis_sum / counters.nis_count : 0.0);
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
