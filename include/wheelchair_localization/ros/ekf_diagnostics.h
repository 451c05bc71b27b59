#ifndef WHEELCHAIR_LOCALIZATION_ROS_EKF_DIAGNOSTICS_H
#define WHEELCHAIR_LOCALIZATION_ROS_EKF_DIAGNOSTICS_H

#include <memory>
#include <string>
#include <vector>

#include <diagnostic_updater/diagnostic_updater.h>

#include "wheelchair_localization/chair/chair_model.h"
#include "wheelchair_localization/filter/fusion_scheduler.h"
#include "wheelchair_localization/ros/sensor_subscriber.h"

namespace wheelchair_localization
{
namespace ros_interface
{

// /diagnostics for ekf_node: one status for the filter, one per sensor
// (messages, fusions, each kind of rejection, last NIS, silence).
class EkfDiagnostics
{
public:
  // chair_model: nullptr when the wheelchair options are off. private_nh: the node's private namespace,
  // which names its statuses ("ekf_odom: filter"; in filter_host, the hosted node's name, not the process').
  // event_loop: the loop the node runs on (cycle_loop.h), reported with the filter's status.
  EkfDiagnostics(const filter::FusionScheduler& scheduler,
                 const std::vector<std::unique_ptr<SensorSubscriber>>& sensors, const TransformLookup& transforms,
                 double sensor_timeout_s, const chair::ChairModel* chair_model, const ros::NodeHandle& private_nh,
                 const std::string& event_loop);
  // Rate-limited by diagnostic_updater (about 1 Hz); cheap to call every cycle.
  void update() { updater_.update(); }
  // diagnostic_updater waits for the clock to pass its next due time, which after a jump back is
  // far ahead: publish now and count the jump.
  void clockJumpedBack(double jump_s);

private:
  void filterStatus(diagnostic_updater::DiagnosticStatusWrapper& status);
  void sensorStatus(std::size_t index, diagnostic_updater::DiagnosticStatusWrapper& status);
  void chairModelStatus(diagnostic_updater::DiagnosticStatusWrapper& status);

  const filter::FusionScheduler& scheduler_;
  const std::vector<std::unique_ptr<SensorSubscriber>>& sensors_;
  const TransformLookup& transforms_;
  const chair::ChairModel* chair_model_;
  double silence_warning_s_;
  std::string event_loop_;
  std::uint64_t time_jumps_ = 0;
  double last_time_jump_s_ = 0.0;
  diagnostic_updater::Updater updater_;
  std::vector<std::uint64_t> rejected_at_last_report_;
  std::vector<std::uint64_t> no_transform_at_last_report_;
};

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_EKF_DIAGNOSTICS_H
