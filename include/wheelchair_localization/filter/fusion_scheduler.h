// Feeds measurements to the EKF in time order: the queue between sensor
// callbacks and the filter, robot_localization's sensor_timeout prediction,
// and its handling of late data. A measurement older than the filter's state is
// corrected without a prediction, as robot_localization's
// FilterBase::processMeasurement does; with smooth_lagged_data the filter is
// instead rewound through a bounded history and everything since is fused again
// in time order (and where the history is too short, corrected as without it).
// As in robot_localization's callbacks, a measurement older than its own
// sensor's previous one, or than the last set_pose, is rejected and counted.
#ifndef WHEELCHAIR_LOCALIZATION_FILTER_FUSION_SCHEDULER_H
#define WHEELCHAIR_LOCALIZATION_FILTER_FUSION_SCHEDULER_H

#include <cstdint>
#include <deque>
#include <queue>
#include <vector>

#include "wheelchair_localization/filter/ekf.h"
#include "wheelchair_localization/filter/measurement_adjuster.h"

namespace wheelchair_localization
{
namespace filter
{

struct SchedulerOptions
{
  // With no measurement for this long, the filter predicts up to "now".
  double sensor_timeout_s = 0.1;
  // Late measurements: rewind and re-fuse (true), or correct without predicting (false).
  bool smooth_lagged_data = false;
  double history_length_s = 0.0;
  // Without smoothing, a measurement at most this late may be restated by the adjuster.
  double late_measurement_limit_s = 0.0;
};

struct SensorCounters
{
  std::uint64_t received = 0;
  std::uint64_t fused = 0;
  std::uint64_t rejected_invalid = 0;
  std::uint64_t rejected_by_gate = 0;
  std::uint64_t rejected_numerical = 0;
  std::uint64_t rejected_out_of_order = 0;            // older than this sensor's previous measurement
  std::uint64_t rejected_before_set_pose = 0;         // older than the last set_pose
  std::uint64_t rejected_from_before_clock_jump = 0;  // stamped in the times the clock jumped back over
  // Older than the filter's state: corrected without a prediction (not a rejection).
  std::uint64_t corrected_late = 0;
  std::uint64_t dropped_by_model = 0;  // a MeasurementAdjuster declined it (e.g. a disturbed compass)
  // Normalised innovation squared of the last fused or gated measurement,
  // and its running sum over `nis_count` measurements (for consistency checks).
  double last_nis = 0.0;
  double nis_sum = 0.0;
  std::uint64_t nis_count = 0;
  std::uint64_t nis_rows = 0;  // the summed NIS' degrees of freedom: nis_sum / nis_rows is 1 when consistent
};

class FusionScheduler
{
public:
  FusionScheduler(const EkfOptions& ekf_options, const SchedulerOptions& options);

  void enqueue(const Measurement& measurement);
  // Not owned; nullptr for none. Incompatible with smooth_lagged_data (a rewind would adjust twice).
  void setAdjuster(MeasurementAdjuster* adjuster) { adjuster_ = adjuster; }

  // Fuses every queued measurement stamped at or before now_s, oldest first;
  // predicts to now_s instead when no sensor has spoken for sensor_timeout_s.
  // Returns how many measurements were fused.
  int integrateUpTo(double now_s);

  // Forgets queue and history and restarts the filter (reset_on_time_jump, reset).
  void reset();
  // set_pose: the given state holds from time_s on; older measurements are rejected.
  void setState(const StateVector& state, const StateMatrix& covariance, double time_s);
  // The clock jumped back from jumped_from_s to time_s and the estimate is kept: it now holds at
  // time_s, and what is queued, the history and every sensor's last time are forgotten (they belong to
  // the old times). Until the clock is back at jumped_from_s, a measurement stamped well ahead of it
  // is one of the old times still in flight, and is rejected: queued, it would hold its sensor's
  // later messages back as out of order until the clock caught up.
  void restampState(double time_s, double jumped_from_s);

  const Ekf& filter() const { return ekf_; }
  // Time of the filter's state (its last measurement or timeout prediction).
  double stateTime() const { return state_time_s_; }
  // Changes whenever the state may have: a late correction changes the state but not its time.
  std::uint64_t stateRevision() const { return revision_; }
  const std::vector<SensorCounters>& sensorCounters() const { return sensors_; }
  std::size_t queuedCount() const { return queue_.size(); }
  std::uint64_t timeoutPredictions() const { return timeout_predictions_; }
  std::uint64_t rewinds() const { return rewinds_; }
  // smooth_lagged_data: late measurements older than the history (corrected without prediction).
  std::uint64_t rewindsBeyondHistory() const { return rewinds_beyond_history_; }

private:
  struct LaterFirst
  {
    bool operator()(const Measurement& a, const Measurement& b) const { return a.time_s > b.time_s; }
  };
  // One step of the filter: a measurement, or a timeout prediction to time_s.
  struct HistoryEntry
  {
    double time_s;
    bool has_measurement;
    Measurement measurement;
    UpdateOutcome outcome;
    StateVector state_before;
    StateMatrix covariance_before;
    double state_time_before_s;
    bool initialized_before;
  };

  SensorCounters& countersFor(int sensor_id);
  // False (and counted) when robot_localization would ignore the measurement on arrival.
  bool admit(const Measurement& measurement);
  void count(const Measurement& measurement, const UpdateResult& result);
  void uncount(const Measurement& measurement, UpdateOutcome outcome);
  // Returns true when the measurement was fused.
  bool process(const Measurement& measurement);
  // Restores the filter to before the oldest history entry later than time_s
  // and re-queues the measurements recorded after it. False if history is too short.
  bool rewindTo(double time_s);
  void trimHistory();

  Ekf ekf_;
  SchedulerOptions options_;
  double state_time_s_ = 0.0;
  std::priority_queue<Measurement, std::vector<Measurement>, LaterFirst> queue_;
  std::deque<HistoryEntry> history_;
  std::vector<SensorCounters> sensors_;
  std::vector<double> last_sensor_time_s_;  // per sensor id; -inf before the first
  double set_pose_time_s_;                  // -inf before the first set_pose
  double now_s_;                            // of the last integrateUpTo
  double jumped_from_s_;                    // -inf unless the clock is replaying times it jumped back over
  std::uint64_t timeout_predictions_ = 0;
  std::uint64_t rewinds_ = 0;
  std::uint64_t rewinds_beyond_history_ = 0;
  std::uint64_t revision_ = 0;
  MeasurementAdjuster* adjuster_ = nullptr;
};

}  // namespace filter
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_FILTER_FUSION_SCHEDULER_H
