// The encoders measure tyre-surface travel, and a tyre's rolling radius moves
// by a percent or so with load and pressure: UMBmark calibrates the two wheels'
// ratio and the wheelbase, not this common scale, and on a long route it is
// the odometry's largest remaining error. The GPS observes it over distance:
// the displacement between two fixes a window apart against the odometry's
// displacement over the same time (its forward speed integrated along the
// filter's heading). The GPS error of such a displacement is the change of its
// Gauss-Markov bias plus two white errors (each fix's reported variance split
// between bias and fix-to-fix jitter in the ratio of their variances), which
// sets each comparison's weight;
// comparisons that disagree beyond the gate (multipath) are not used. A
// receiver's Doppler ground speed observes the scale far better (no slowly
// wandering error): it is compared with the odometry's speed while the chair
// drives steadily straight, so the GPS' latency and the antenna's lever arm do
// not matter. A scalar Kalman filter on the scale (a slow random walk), beside
// the main filter. ROS-free.
#ifndef WHEELCHAIR_LOCALIZATION_CHAIR_ODOMETRY_SCALE_ESTIMATOR_H
#define WHEELCHAIR_LOCALIZATION_CHAIR_ODOMETRY_SCALE_ESTIMATOR_H

#include <cstdint>

#include "wheelchair_localization/chair/steady_driving_detector.h"

namespace wheelchair_localization
{
namespace chair
{

struct OdometryScaleOptions
{
  double initial_std = 0.02;                // of the scale (1 = the calibration is right)
  double random_walk_per_sqrt_s = 1e-5;     // tyre pressure and load change slowly
  double window_s = 60.0;                   // fixes this far apart are compared
  double min_displacement_m = 20.0;         // shorter displacements tell little and are skipped
  double gps_bias_std_m = 2.0;              // the GPS' Gauss-Markov bias, as in GpsBiasModel
  double gps_bias_time_constant_s = 300.0;
  double gps_white_noise_std_m = 0.5;       // the receiver's fix-to-fix jitter
  double gate_chi_square = 13.8;            // displacements: 2 dof, 99.9%
  double speed_gate_chi_square = 10.83;     // ground speeds: 1 dof, 99.9%
  // Ground speeds are used while the chair drives steadily straight (SteadyDrivingDetector).
  SteadyDrivingOptions steady;
  // A receiver reports each epoch's speed twice (RMC and VTG): speeds closer than this are one.
  double min_speed_interval_s = 0.5;
};

class OdometryScaleEstimator
{
public:
  explicit OdometryScaleEstimator(const OdometryScaleOptions& options);

  // The odometry's own (unscaled) forward speed at time_s, with the filter's heading then.
  void addOdometry(double time_s, double forward_speed_mps, double yaw_rad);
  // A fix the GPS model accepted, in the world frame, with its reported variance per axis (m^2).
  void addFix(double time_s, double x_m, double y_m, double reported_variance_m2);

  // A GPS ground speed (m/s, from Doppler) with its variance ((m/s)^2).
  void addGroundSpeed(double time_s, double speed_mps, double variance_m2ps2);

  double scale() const { return scale_; }
  double variance() const { return variance_; }
  std::uint64_t comparisons() const { return comparisons_; }  // displacements and speeds used or gated
  std::uint64_t rejected() const { return rejected_; }
  // After a jump of the clock: the scale and its variance stay, comparisons start afresh.
  void restartClock();

private:
  struct Anchor
  {
    double time_s, x_m, y_m, white_variance_m2, odometry_x_m, odometry_y_m;
  };

  void predict(double time_s);
  // The scalar update for z = scale h + e, in the terms both kinds of observation share:
  // h^T h, h^T y, y^T y (y = z - scale h) and the variance r of each of e's (independent) components.
  void update(double hh, double hy, double yy, double r, double gate_chi_square);

  OdometryScaleOptions options_;
  double scale_ = 1.0;
  double variance_;
  double time_s_ = -1.0;
  // The unscaled odometry integrated in the world frame since the start.
  double odometry_x_m_ = 0.0, odometry_y_m_ = 0.0;
  // The last seconds of odometry samples (the steadiness test, and the integration's previous sample).
  SteadyDrivingDetector recent_;
  double last_ground_speed_time_s_ = -1e300;
  bool anchored_ = false;
  Anchor anchor_{};
  std::uint64_t comparisons_ = 0;
  std::uint64_t rejected_ = 0;
};

}  // namespace chair
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_CHAIR_ODOMETRY_SCALE_ESTIMATOR_H
