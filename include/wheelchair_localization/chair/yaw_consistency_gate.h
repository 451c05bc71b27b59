// Magnetic disturbance check for an AHRS's absolute yaw. Near steel the
// compass-based yaw drifts away from what the gyro integrates; the gate
// compares the two over a sliding window and, when they disagree beyond what
// their noise allows (a chi-square test on the normalised difference), stops
// the absolute yaw until they agree again and the yaw is back within the
// filter's own uncertainty. ROS-free.
#ifndef WHEELCHAIR_LOCALIZATION_CHAIR_YAW_CONSISTENCY_GATE_H
#define WHEELCHAIR_LOCALIZATION_CHAIR_YAW_CONSISTENCY_GATE_H

#include <cstdint>
#include <deque>

namespace wheelchair_localization
{
namespace chair
{

class YawConsistencyGate
{
public:
  // window_s: comparison span; threshold: chi-square (1 dof) bound on the normalised
  // difference; rate_noise_density: the integrated yaw rate's white-noise variance per second (rad^2/s);
  // local_deviation_variance: how much (rad^2) an undisturbed compass varies from place to place;
  // recovery_s: how long the compass must agree again before it is trusted again.
  YawConsistencyGate(double window_s, double threshold, double rate_noise_density_rad2ps,
                     double local_deviation_variance_rad2, double recovery_s);

  // An angular-rate sample (bias corrected) to integrate, at time_s.
  void addRate(double time_s, double yaw_rate_radps);
  // An absolute yaw sample with its variance (absolute accuracy) and jitter variance (between
  // successive samples), the variance of the rate's remaining bias (rad^2/s^2: over a window of T
  // seconds it is a heading error of T times that bias), and the filter's predicted yaw and variance;
  // returns whether the yaw may be fused.
  bool accept(double time_s, double yaw_rad, double yaw_variance, double jitter_variance, double rate_bias_variance,
              double predicted_yaw_rad, double predicted_variance);

  bool disturbed() const { return disturbed_; }
  double lastWindowStatistic() const { return last_statistic_; }
  std::uint64_t disturbances() const { return disturbances_; }
  std::uint64_t rateGaps() const { return rate_gaps_; }  // the window restarted after a gap in the rates
  // After a jump of the clock: the window starts again; a disturbed compass stays disturbed and
  // its recovery time counts from the next sample.
  void restartClock();

private:
  struct Sample
  {
    double time_s;
    double yaw_rad;
    double integrated_rad;
  };
  double window_s_, threshold_, rate_noise_density_, local_deviation_variance_, recovery_s_;
  double integrated_rad_ = 0.0;
  double last_rate_time_s_ = -1.0;
  double last_rate_ = 0.0;
  std::deque<Sample> samples_;
  bool disturbed_ = false;
  double disturbed_since_s_ = 0.0;
  bool restart_recovery_ = false;
  double last_statistic_ = 0.0;
  std::uint64_t disturbances_ = 0;
  std::uint64_t rate_gaps_ = 0;
};

}  // namespace chair
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_CHAIR_YAW_CONSISTENCY_GATE_H
