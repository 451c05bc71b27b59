// How noisy the receiver's Doppler velocity really is, learnt from the chair itself: while it drives
// steadily straight its true velocity across its heading is nil (a wheelchair does not slip sideways),
// so the velocity the receiver reports across the heading is the receiver's noise alone, independent
// of the odometry scale the speed along the heading is to measure. A datasheet's velocity accuracy
// (the BU-353's 0.1 m/s) holds in open sky on a still antenna; under trees, near buildings and on a
// vibrating chair the spread is larger, and a filter that believed the datasheet there would learn
// the receiver's noise as the wheels' scale. ROS-free.
#ifndef WHEELCHAIR_LOCALIZATION_CHAIR_DOPPLER_NOISE_ESTIMATOR_H
#define WHEELCHAIR_LOCALIZATION_CHAIR_DOPPLER_NOISE_ESTIMATOR_H

namespace wheelchair_localization
{
namespace chair
{

class DopplerNoiseEstimator
{
public:
  // Older samples fade over memory_samples (the receiver's surroundings change as the chair moves
  // on); the spread is trusted once min_samples (faded) are in.
  explicit DopplerNoiseEstimator(double min_samples = 10.0, double memory_samples = 30.0)
    : min_samples_(min_samples)
    , forgetting_(1.0 - 1.0 / memory_samples)
  {}

  // One velocity across the heading (m/s), taken while driving steadily straight.
  void addCrossTrack(double cross_track_mps);
  // Whether enough cross-track samples are in to say how noisy the receiver is. Until then its
  // velocities are not to be fused: the datasheet's figure may be a third of the truth (see above),
  // and the first speeds would teach the scale three to ten times the weight they deserve.
  bool learnt() const { return samples_ >= min_samples_; }
  // The per-axis variance (m^2/s^2) to fuse a velocity with: the cross-track spread (its mean square,
  // raised by n / (n - 2) for the few samples it rests on: a Student-t's variance) or the reported
  // one where that is larger.
  double variance(double reported_variance) const;
  void reset() { sum_squares_ = samples_ = 0.0; }

private:
  double min_samples_, forgetting_;
  double sum_squares_ = 0.0, samples_ = 0.0;  // faded
};

}  // namespace chair
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_CHAIR_DOPPLER_NOISE_ESTIMATOR_H
