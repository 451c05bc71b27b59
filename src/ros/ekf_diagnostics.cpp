#include "wheelchair_localization/ros/ekf_diagnostics.h"

#include <algorithm>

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
  return c.rejected_invalid + c.rejected_by_gate + c.rejected_numerical + c.rejected_late;
}

}  // namespace

EkfDiagnostics::EkfDiagnostics(const filter::FusionScheduler& scheduler,
                               const std::vector<std::unique_ptr<SensorSubscriber>>& sensors,
                               double sensor_timeout_s, const chair::ChairModel* chair_model)
  : scheduler_(scheduler)
  , sensors_(sensors)
  , chair_model_(chair_model)
  , silence_warning_s_(std::max(kMinSilenceWarning_s, sensor_timeout_s))
  , rejected_at_last_report_(sensors.size(), 0)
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

void EkfDiagnostics::chairModelStatus(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  const chair::ChairModelStatus s = chair_model_->status();
  if (s.compass_disturbed)
  {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "compass disturbed: absolute yaw not fused");
  }
  else
  {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, s.stationary ? "still" : "moving");
  }
  status.add("zero-velocity updates", s.zero_velocity_updates);
  status.add("gyro bias x (rad/s)", s.gyro_bias_radps[0]);
  status.add("gyro bias y (rad/s)", s.gyro_bias_radps[1]);
  status.add("gyro bias z (rad/s)", s.gyro_bias_radps[2]);
  status.add("compass disturbances", s.compass_disturbances);
  status.add("yaw samples skipped", s.yaw_samples_skipped);
  status.add("gyro gaps (compass window restarted)", s.gyro_gaps);
  status.add("GPS bias x (m)", s.gps_bias_m[0]);
  status.add("GPS bias y (m)", s.gps_bias_m[1]);
  status.add("GPS fixes gated", s.gps_fixes_gated);
  status.add("late GPS fixes moved to the state time", s.gps_fixes_restated);
  status.add("late wheel speeds fused at the state time", s.odometry_restated);
  status.add("odometry scale", s.odometry_scale);
  status.add("odometry scale std", s.odometry_scale_std);
  status.add("odometry scale comparisons", s.odometry_scale_comparisons);
  status.add("odometry scale comparisons rejected", s.odometry_scale_rejected);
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
  status.add("state time (s)", scheduler_.stateTime());
  status.add("predictions", ekf.counters().predictions);
  status.add("fused", ekf.counters().fused);
  status.add("timeout predictions", scheduler_.timeoutPredictions());
  status.add("rewinds for lagged data", scheduler_.rewinds());
  status.add("covariance repairs", ekf.counters().covariance_repairs);
  status.add("queued measurements", scheduler_.queuedCount());
}

void EkfDiagnostics::sensorStatus(std::size_t index, diagnostic_updater::DiagnosticStatusWrapper& status)
{
  const SensorSubscriber& sensor = *sensors_[index];
  const auto& all = scheduler_.sensorCounters();
  const filter::SensorCounters counters =
      index < all.size() ? all[index] : filter::SensorCounters();
  const double silence_s = sensor.secondsSinceLastMessage(ros::Time::now());
  const std::uint64_t rejected = totalRejected(counters) + sensor.dropped_no_transform();
  if (sensor.messages() == 0)
  {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no messages yet");
  }
  else if (silence_s > silence_warning_s_)
  {
    status.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "silent for %.1f s (timed out)", silence_s);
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
  status.add("messages", sensor.messages());
  status.add("seconds since last message", silence_s);
  status.add("measurements queued", counters.received);
  status.add("fused", counters.fused);
  status.add("rejected: invalid (NaN/Inf, bad covariance)", counters.rejected_invalid);
  status.add("rejected: Mahalanobis gate", counters.rejected_by_gate);
  status.add("rejected: numerical", counters.rejected_numerical);
  status.add("rejected: older than filter state", counters.rejected_late);
  status.add("dropped: no transform", sensor.dropped_no_transform());
  status.add("dropped by the wheelchair model", counters.dropped_by_model);
  status.add("last NIS", counters.last_nis);
  status.add("mean NIS", counters.nis_count > 0 ? counters.nis_sum / counters.nis_count : 0.0);
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
