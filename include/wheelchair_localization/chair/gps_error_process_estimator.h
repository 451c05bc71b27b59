// How fast the GPS error wanders, learnt from the fixes against the chair's own dead reckoning. A
// receiver's error is a Gauss-Markov process whose size and correlation time depend on its sky and
// surroundings (0.5 to 5 m, half a minute to a quarter of an hour: no one setting fits every street),
// and a filter that assumes it wanders slower than it does takes the wander for the chair's motion.
// Over a few seconds the wheels and the gyro know the chair's displacement to centimetres, so the
// difference d = fix - dead reckoning changes by the GPS error's change alone; its structure function
//   V(L) = E[(d(t + L) - d(t))^2] / 2 per axis = w^2 + sigma^2 (1 - exp(-L / tau))  (+ dead reckoning)
// grows from the white part w^2 at short lags with the slope 2 sigma^2 / tau, the wander rate this
// returns (never below the configured process': learning only ever makes the filter trust the GPS
// less). The dead reckoning's own error over the long lag adds to the slope: conservative too.
// Not the filter's innovations: a filter that follows a wandering GPS absorbs its wander into its
// position, and its innovations then look as small as it expects. ROS-free.
#ifndef WHEELCHAIR_LOCALIZATION_CHAIR_GPS_ERROR_PROCESS_ESTIMATOR_H
#define WHEELCHAIR_LOCALIZATION_CHAIR_GPS_ERROR_PROCESS_ESTIMATOR_H

#include <deque>

#include "wheelchair_localization/chair/multipath_step_detector.h"

namespace wheelchair_localization
{
namespace chair
{

struct GpsErrorProcessOptions
{
  // The lags compared (s): consecutive fixes, and one long enough for the wander to show above the
  // white noise yet short enough for the dead reckoning to stay centimetre-good (15 m at a walk).
  double short_lag_s = 1.0;
  double long_lag_s = 10.0;
  // The configured process counts as prior_fixes fixes' worth; older fixes fade over memory_fixes (the
  // sky and the surroundings change as the chair moves on).
  double prior_fixes = 20.0;
  double memory_fixes = 120.0;
};

class GpsErrorProcessEstimator
{
public:
  // The configured process: white std (m) and the Gauss-Markov part's std (m) and time constant (s).
  GpsErrorProcessEstimator(const GpsErrorProcessOptions& options, double white_std_m, double bias_std_m,
                           double bias_time_constant_s);

  // The wheels' forward speed (m/s) at time_s, with the filter's heading (rad) then.
  void addOdometry(double time_s, double forward_speed_mps, double yaw_rad);
  // A fix against the dead reckoning and what was learnt before it; false when there is no dead
  // reckoning to compare it with.
  bool compare(double time_s, double x_m, double y_m, FixAgainstDeadReckoning& difference) const;
  // Learns from a compared fix, held as a multipath jump or not: a sky full of reflections is one to
  // trust less over minutes too (the wander rate it shows rises).
  void learn(const FixAgainstDeadReckoning& difference);
  // compare() and learn().
  void addFix(double time_s, double x_m, double y_m);
  // 2 sigma^2 / tau (m^2/s): the configured rate, or the fixes' when they show a faster wander.
  double wanderRate() const;
  double configuredWanderRate() const { return configured_rate_; }
  // After a clock jump or a gap in the odometry: the dead reckoning restarts, what was learnt stays.
  void restartClock();

private:
  struct Difference
  {
    double time_s, x_m, y_m;  // fix - dead reckoning
  };
  struct FadedMean
  {
    double sum = 0.0, weight = 0.0;
  };
  void accumulate(FadedMean& mean, const Difference& earlier, const Difference& later) const;
  // V(lag) with the configured process standing in for prior_fixes fixes.
  double structureValue(const FadedMean& mean, double lag_s) const;
  const Difference* atLag(double time_s, double lag_s) const;
  // For MultipathStepDetector: never below what the fixes themselves show (a receiver far noisier than
  // the prior must not have its jitter taken for jumps while the prior still weighs), and infinite
  // until enough pairs are in.
  double seenValue(const FadedMean& mean) const;
  double jumpTestOneSecondVariance() const;
  double jumpTestWanderRate() const;

  GpsErrorProcessOptions options_;
  double white_variance_, configured_rate_, forgetting_;
  double odometry_time_s_ = -1.0, odometry_speed_mps_ = 0.0, odometry_yaw_rad_ = 0.0;
  double dead_reckoning_x_m_ = 0.0, dead_reckoning_y_m_ = 0.0, distance_m_ = 0.0;
  unsigned dead_reckoning_epoch_ = 0;
  std::deque<Difference> history_;
  FadedMean short_, long_;
};

}  // namespace chair
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_CHAIR_GPS_ERROR_PROCESS_ESTIMATOR_H
