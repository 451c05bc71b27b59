// A hook between the scheduler's prediction to a measurement's time and the
// update: models that need the predicted state (bias states kept beside the
// filter, consistency gates, pseudo-measurements) adjust or drop the
// measurement there, and learn from the update's result afterwards.
#ifndef WHEELCHAIR_LOCALIZATION_FILTER_MEASUREMENT_ADJUSTER_H
#define WHEELCHAIR_LOCALIZATION_FILTER_MEASUREMENT_ADJUSTER_H

#include "wheelchair_localization/filter/ekf.h"
#include "wheelchair_localization/filter/measurement.h"

namespace wheelchair_localization
{
namespace filter
{

class MeasurementAdjuster
{
public:
  virtual ~MeasurementAdjuster() = default;
  // `predicted` is the filter at the measurement's time. Return false to drop the measurement.
  virtual bool adjust(const Ekf& predicted, Measurement& measurement) = 0;
  // Instead of adjust, for the measurement that initialises the filter (its values and covariance become
  // the state's): raise the variances the model would raise, changing nothing else.
  virtual void initializing(Measurement& /*measurement*/) {}
  // After adjust: the measurement's model at the predicted state, for a filter with bias states.
  // Return false to fuse it as a plain selection.
  virtual bool linearize(const Ekf& predicted, const Measurement& measurement, MeasurementJacobian& jacobian)
  {
    (void)predicted;
    (void)measurement;
    (void)jacobian;
    return false;
  }
  virtual void afterUpdate(const Measurement& measurement, const UpdateResult& result) = 0;
  // Before each prediction of a filter with bias states: a model that learns from the data how fast a
  // bias wanders changes `process` (the filter's, see Ekf::setBiasProcess) and returns true.
  virtual bool learnedBiasProcess(BiasStateOptions& process)
  {
    (void)process;
    return false;
  }
  // The filter restarted (reset, set_pose): forget everything learnt.
  virtual void reset() {}
  // The clock jumped back and the filter kept its estimate: keep what was learnt, forget the times.
  virtual void restartClock() {}
  // A measurement older than the filter (by at most SchedulerOptions::late_measurement_limit_s):
  // return true after restating it at state_time_s (e.g. moving a position by the filter's
  // velocity over the lag), false to have it corrected without prediction (robot_localization).
  virtual bool bringForward(const Ekf& filter, Measurement& measurement, double state_time_s)
  {
    (void)filter;
    (void)measurement;
    (void)state_time_s;
    return false;
  }
};

}  // namespace filter
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_FILTER_MEASUREMENT_ADJUSTER_H
