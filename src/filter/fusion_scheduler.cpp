#include "wheelchair_localization/filter/fusion_scheduler.h"

#include <algorithm>
#include <limits>

namespace wheelchair_localization
{
namespace filter
{

namespace
{

void adjustOutcomeCount(SensorCounters& counters, UpdateOutcome outcome, int delta)
{
  switch (outcome)
  {
    case UpdateOutcome::kFused:
    case UpdateOutcome::kInitialized:
      counters.fused += delta;
      break;
    case UpdateOutcome::kRejectedInvalid:
      counters.rejected_invalid += delta;
      break;
    case UpdateOutcome::kRejectedByGate:
      counters.rejected_by_gate += delta;
      break;
    case UpdateOutcome::kRejectedNumerical:
      counters.rejected_numerical += delta;
      break;
  }
}

constexpr double kNever = -std::numeric_limits<double>::infinity();
// After the clock jumped back, how far ahead of it a new measurement may be stamped (a sensor's clock
// a little ahead, a message stamped at the next tick) without being taken for one of the old times.
constexpr double kFutureStampMargin_s = 0.5;

}  // namespace

FusionScheduler::FusionScheduler(const EkfOptions& ekf_options, const SchedulerOptions& options)
  : ekf_(ekf_options)
  , options_(options)
  , set_pose_time_s_(kNever)
  , now_s_(kNever)
  , jumped_from_s_(kNever)
{}

SensorCounters& FusionScheduler::countersFor(int sensor_id)
{
  if (sensor_id >= static_cast<int>(sensors_.size()))
  {
    sensors_.resize(sensor_id + 1);
    last_sensor_time_s_.resize(sensor_id + 1, kNever);
  }
  return sensors_[sensor_id];
}

bool FusionScheduler::admit(const Measurement& measurement)
{
  SensorCounters& counters = countersFor(measurement.sensor_id);
  double& last_time_s = last_sensor_time_s_[measurement.sensor_id];
  if (measurement.time_s < set_pose_time_s_)
  {
    ++counters.rejected_before_set_pose;
    return false;
  }
  if (measurement.time_s > now_s_ + kFutureStampMargin_s && measurement.time_s <= jumped_from_s_)
  {
    ++counters.rejected_from_before_clock_jump;
    return false;
  }
  // Parts of one message share its time, so only an earlier time is out of order.
  if (measurement.time_s < last_time_s)
  {
    ++counters.rejected_out_of_order;
    return false;
  }
  last_time_s = measurement.time_s;
  return true;
}

void FusionScheduler::enqueue(const Measurement& measurement)
{
  ++countersFor(measurement.sensor_id).received;
  if (admit(measurement))
  {
    queue_.push(measurement);
  }
}

int FusionScheduler::integrateUpTo(double now_s)
{
  now_s_ = now_s;
  if (now_s >= jumped_from_s_)
  {
    jumped_from_s_ = kNever;  // the clock is past the times it jumped back over
  }
  int fused = 0;
  bool processed_any = false;
  while (!queue_.empty() && queue_.top().time_s <= now_s)
  {
    Measurement measurement = queue_.top();
    queue_.pop();
    processed_any = true;
    if (ekf_.isInitialized() && measurement.time_s < state_time_s_)
    {
      const bool restated = !options_.smooth_lagged_data && adjuster_ != nullptr &&
                            state_time_s_ - measurement.time_s <= options_.late_measurement_limit_s &&
                            adjuster_->bringForward(ekf_, measurement, state_time_s_);
      if (restated)
      {
        measurement.time_s = state_time_s_;
      }
      else if (options_.smooth_lagged_data && rewindTo(measurement.time_s))
      {
        // The filter is back before the measurement; it is fused in its place below.
      }
      else
      {
        // robot_localization: no prediction backwards, the correction applies to the current state.
        if (options_.smooth_lagged_data)
        {
          // Recorded at the state's time, so that the history stays in time order for later rewinds.
          ++rewinds_beyond_history_;
          measurement.time_s = state_time_s_;
        }
        ++countersFor(measurement.sensor_id).corrected_late;
      }
    }
    if (process(measurement))
    {
      ++fused;
    }
  }
  if (!processed_any && ekf_.isInitialized() && now_s - state_time_s_ >= options_.sensor_timeout_s)
  {
    if (options_.smooth_lagged_data)
    {
      history_.push_back(HistoryEntry{ now_s, false, Measurement(), UpdateOutcome::kFused, ekf_.state(),
                                       ekf_.covariance(), state_time_s_, true });
    }
    ekf_.predict(now_s - state_time_s_);
    state_time_s_ = now_s;
    ++revision_;
    ++timeout_predictions_;
  }
  trimHistory();
  return fused;
}

bool FusionScheduler::process(const Measurement& measurement)
{
  ++revision_;
  HistoryEntry entry{ measurement.time_s, true,          measurement,         UpdateOutcome::kFused, ekf_.state(),
                      ekf_.covariance(),  state_time_s_, ekf_.isInitialized() };
  if (adjuster_ != nullptr && ekf_.hasBiasStates())
  {
    BiasStateOptions process = ekf_.biasProcess();
    if (adjuster_->learnedBiasProcess(process))
    {
      ekf_.setBiasProcess(process);
    }
  }
  if (ekf_.isInitialized())
  {
    ekf_.predict(measurement.time_s - state_time_s_);
  }
  UpdateResult result;
  if (adjuster_ != nullptr && ekf_.isInitialized())
  {
    Measurement adjusted = measurement;
    if (!adjuster_->adjust(ekf_, adjusted))
    {
      ++countersFor(measurement.sensor_id).dropped_by_model;
      state_time_s_ = std::max(state_time_s_, measurement.time_s);
      return false;
    }
    MeasurementJacobian jacobian;
    const bool modelled = ekf_.hasBiasStates() && adjuster_->linearize(ekf_, adjusted, jacobian);
    result = ekf_.correct(adjusted, modelled ? &jacobian : nullptr);
    adjuster_->afterUpdate(adjusted, result);
  }
  else if (adjuster_ != nullptr)
  {
    // The filter takes its first measurement's values and covariance as they are (robot_localization's
    // initialisation): a variance the model raises (a compass floored at a building's disturbance) must be
    // raised first, or the filter starts as sure as the device claims to be.
    Measurement initial = measurement;
    adjuster_->initializing(initial);
    result = ekf_.correct(initial);
  }
  else
  {
    result = ekf_.correct(measurement);
  }
  count(measurement, result);
  // The prediction happened whether or not the measurement was accepted, so the
  // state now belongs to the measurement's time either way.
  state_time_s_ = std::max(state_time_s_, measurement.time_s);
  if (options_.smooth_lagged_data)
  {
    entry.outcome = result.outcome;
    history_.push_back(entry);
  }
  return result.outcome == UpdateOutcome::kFused || result.outcome == UpdateOutcome::kInitialized;
}

void FusionScheduler::count(const Measurement& measurement, const UpdateResult& result)
{
  SensorCounters& counters = countersFor(measurement.sensor_id);
  if (result.outcome == UpdateOutcome::kFused || result.outcome == UpdateOutcome::kRejectedByGate)
  {
    counters.last_nis = result.squared_mahalanobis;
    counters.nis_sum += result.squared_mahalanobis;
    ++counters.nis_count;
    counters.nis_rows += static_cast<std::uint64_t>(result.rows);
  }
  adjustOutcomeCount(counters, result.outcome, +1);
}

// A rewound measurement is processed again; its first outcome must not count twice.
void FusionScheduler::uncount(const Measurement& measurement, UpdateOutcome outcome)
{
  adjustOutcomeCount(countersFor(measurement.sensor_id), outcome, -1);
}

bool FusionScheduler::rewindTo(double time_s)
{
  // Everything after time_s is redone, starting from the state before the
  // oldest step later than time_s; that state must itself be no later than time_s.
  std::size_t first_later = history_.size();
  while (first_later > 0 && history_[first_later - 1].time_s > time_s)
  {
    --first_later;
  }
  if (first_later == history_.size() || history_[first_later].state_time_before_s > time_s)
  {
    return false;
  }
  const HistoryEntry& restore = history_[first_later];
  if (restore.initialized_before)
  {
    ekf_.setState(restore.state_before, restore.covariance_before);
  }
  else
  {
    ekf_.reset();
  }
  state_time_s_ = restore.state_time_before_s;
  for (std::size_t i = first_later; i < history_.size(); ++i)
  {
    if (history_[i].has_measurement)
    {
      uncount(history_[i].measurement, history_[i].outcome);
      queue_.push(history_[i].measurement);
    }
  }
  history_.erase(history_.begin() + static_cast<std::ptrdiff_t>(first_later), history_.end());
  ++rewinds_;
  return true;
}

void FusionScheduler::trimHistory()
{
  while (!history_.empty() && history_.front().time_s < state_time_s_ - options_.history_length_s)
  {
    history_.pop_front();
  }
}

void FusionScheduler::reset()
{
  if (adjuster_ != nullptr)
  {
    adjuster_->reset();
  }
  ekf_.reset();
  queue_ = decltype(queue_)();
  history_.clear();
  state_time_s_ = 0.0;
  ++revision_;
  std::fill(last_sensor_time_s_.begin(), last_sensor_time_s_.end(), kNever);
  set_pose_time_s_ = now_s_ = jumped_from_s_ = kNever;
}

void FusionScheduler::restampState(double time_s, double jumped_from_s)
{
  now_s_ = time_s;
  jumped_from_s_ = jumped_from_s;
  if (adjuster_ != nullptr)
  {
    adjuster_->restartClock();
  }
  queue_ = decltype(queue_)();
  history_.clear();
  std::fill(last_sensor_time_s_.begin(), last_sensor_time_s_.end(), kNever);
  set_pose_time_s_ = kNever;
  state_time_s_ = time_s;
  ++revision_;
}

void FusionScheduler::setState(const StateVector& state, const StateMatrix& covariance, double time_s)
{
  if (adjuster_ != nullptr)
  {
    adjuster_->reset();
  }
  ekf_.setState(state, covariance);
  history_.clear();
  // Measurements older than the new pose would drag it back; drop them.
  decltype(queue_) kept;
  while (!queue_.empty())
  {
    if (queue_.top().time_s >= time_s)
    {
      kept.push(queue_.top());
    }
    queue_.pop();
  }
  queue_ = kept;
  state_time_s_ = time_s;
  set_pose_time_s_ = time_s;
  ++revision_;
}

}  // namespace filter
}  // namespace wheelchair_localization
