// The odometry's scale states (the tyres' common rolling-radius error and the wheels' yaw-rate
// scale) and when a receiver's Doppler speed measures them. ROS-free.
#ifndef WHEELCHAIR_LOCALIZATION_CHAIR_ODOMETRY_SCALE_OPTIONS_H
#define WHEELCHAIR_LOCALIZATION_CHAIR_ODOMETRY_SCALE_OPTIONS_H

#include "wheelchair_localization/chair/steady_driving_detector.h"

namespace wheelchair_localization
{
namespace chair
{

struct OdometryScaleOptions
{
  // The odometry's common scale (and the wheels' yaw-rate scale) as states of the filter, learnt from
  // the GPS fixes and Doppler speeds where there are any; unobserved, they still make the position's
  // covariance grow with the distance driven as a scale error makes the position's error grow.
  bool odometry_scale_estimation = false;
  // The encoders measure tyre-surface travel, and a tyre's rolling radius moves by a percent or so
  // with load and pressure: UMBmark calibrates the wheels' ratio and the wheelbase, not this scale.
  // 1-2 % is a bound, not a standard deviation: an error anywhere within +-2 % has sigma 2 % / sqrt(3).
  double initial_std = 0.012;            // of the scale (1 = the calibration is right)
  double random_walk_per_sqrt_s = 1e-5;  // tyre pressure and load change slowly
  // The wheels' yaw rate errs beyond the common scale by the wheelbase's error and tyre scrub: the
  // contact patches of the chair's drive tyres are some 5 cm wide against a track of about 0.55 m, so
  // the effective wheelbase is uncertain by a few percent. Learnt only where the wheels' yaw rate is
  // fused.
  double odometry_yaw_rate_scale_initial_std = 0.03;
  double speed_gate_chi_square = 10.83;   // ground speeds: 1 dof, 99.9%
  double course_gate_chi_square = 13.82;  // speed and course together (doppler_course): 2 dof, 99.9%
  // Ground speeds are fused while the chair drives steadily straight (SteadyDrivingDetector).
  SteadyDrivingOptions steady;
  // A receiver reports each epoch's speed twice (RMC and VTG): speeds closer than this are one.
  double min_speed_interval_s = 0.5;
  // The same velocity's component across the chair's heading as a measurement of the heading: a
  // wheelchair does not slip sideways, so while it drives straight the receiver's velocity across the
  // heading is speed x heading error plus the receiver's noise (sigma_v / speed in heading, and
  // independent of the fixes' slow wander, unlike the course of their track).
  bool doppler_course = false;
};

}  // namespace chair
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_CHAIR_ODOMETRY_SCALE_OPTIONS_H
