// A parked chair's gyro reads its bias plus noise. The yaw-rate samples that arrive while the wheels say
// the chair is still are held back from the filter and averaged instead, one average per zero-velocity
// update, fused there as a measurement of the bias (rate 0 plus bias). Fused one by one, each would set
// the yaw-rate state, which the next zero-velocity update pins to zero again, so that only the last
// sample before each update taught the bias (half of a 100 Hz gyro's samples beside 50 Hz wheels),
// at the noise the driver reports. A chair's gyro is often noisier than that (vibration mounts, a
// different unit): the scatter the samples show within stops is a measurement of the noise itself, and
// the average's variance takes the larger of the two (the scatter's upper bound). ROS-free.
#ifndef WHEELCHAIR_LOCALIZATION_CHAIR_STILL_GYRO_AVERAGE_H
#define WHEELCHAIR_LOCALIZATION_CHAIR_STILL_GYRO_AVERAGE_H

#include <cstdint>

namespace wheelchair_localization
{
namespace chair
{

class StillGyroAverage
{
public:
  // A yaw-rate sample (rad/s, bias not removed) of a still chair, with the variance its driver reports.
  void add(double rate_radps, double reported_variance_rad2ps2);

  // The samples held since the last take().
  int count() const { return pending_count_; }
  // Whether the held samples may be fused: some are held, and the scatter is known well enough to weigh
  // them by (kMinScatterDof; until then they are held on).
  bool ready() const;
  double mean() const { return pending_count_ > 0 ? pending_sum_ / pending_count_ : 0.0; }
  // The variance (rad^2/s^2) of mean(): a sample's noise variance over the count.
  double meanVariance() const;
  // A sample's noise variance: the larger of the reported one and what the scatter seen within stops so
  // far says it is at most, nine times in ten (the reported one until the scatter has kMinScatterDof).
  double sampleVariance() const;

  // The average was fused (or rejected): the next one starts with the next sample.
  void take();
  // The chair moved, or the wheels fell silent: the held samples are dropped and the stop ends (its
  // scatter is kept for the next stops: the noise belongs to the gyro, not to the stop).
  void endStop();

  std::uint64_t samplesAveraged() const { return samples_averaged_; }
  std::uint64_t samplesDropped() const { return samples_dropped_; }

private:
  int scatterDof() const;

  // Held since the last take.
  int pending_count_ = 0;
  double pending_sum_ = 0.0;
  double pending_reported_sum_ = 0.0;
  // The current stop's running mean and sum of squared deviations (Welford).
  int stop_count_ = 0;
  double stop_mean_ = 0.0;
  double stop_squares_ = 0.0;
  // Finished stops' squared deviations and their degrees of freedom.
  double pooled_squares_ = 0.0;
  int pooled_dof_ = 0;
  double last_reported_variance_ = 0.0;
  std::uint64_t samples_averaged_ = 0;
  std::uint64_t samples_dropped_ = 0;
};

}  // namespace chair
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_CHAIR_STILL_GYRO_AVERAGE_H
