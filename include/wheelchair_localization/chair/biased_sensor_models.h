// The chair's sensors as measurements of the filter's augmented state (biasStateOptions):
// each function turns the selection jacobian of one sensor's measurement into that sensor's model,
// linearised at the predicted state. Rows the model does not concern keep the selection.
//   gyro rates        h = omega + b_gyro                          (per axis)
//   still gyro        h = omega_z + b_gyro_z   (a still chair's averaged yaw rates, StillGyroAverage;
//                                          the one rate row that moves its bias: the rate is known)
//   wheel speed       h = (1 + s) vx                               (s: the odometry's common scale error)
//   wheel yaw rate    h = (1 + s + w) omega_z                      (w: the wheelbase's and scrub's share)
//   GPS fix           h = p + b_gps                                (x, y; a Gauss-Markov bias)
//   Doppler speed     h = |(vx, vy)|       (no scale: what the wheels are judged by; the receiver's
//                                          velocity along the heading, see ChairModel::adjustGroundSpeed)
//   Doppler course    h = vy + vx (yaw - yaw0)  (doppler_course: the velocity across the heading yaw0
//                                          it was taken at; a chair does not slip sideways)
// Otherwise a sensor's update does not move its own bias (MeasurementJacobian::frozen says why). ROS-free.
#ifndef WHEELCHAIR_LOCALIZATION_CHAIR_BIASED_SENSOR_MODELS_H
#define WHEELCHAIR_LOCALIZATION_CHAIR_BIASED_SENSOR_MODELS_H

#include "wheelchair_localization/filter/ekf.h"
#include "wheelchair_localization/filter/measurement_jacobian.h"

namespace wheelchair_localization
{
namespace chair
{

void linearizeGyroRates(const filter::Ekf& predicted, const filter::Measurement& measurement,
                        filter::MeasurementJacobian& jacobian);

// Row `row` of a zero-velocity update: the still gyro's averaged yaw rate.
void linearizeStillGyroAverage(const filter::Ekf& predicted, int row, filter::MeasurementJacobian& jacobian);

// The compass' yaw: the heading plus the compass offset state.
void linearizeCompassYaw(const filter::Ekf& predicted, const filter::Measurement& measurement,
                         filter::MeasurementJacobian& jacobian);

// `yaw_rate_scale`: whether the wheels' yaw rate carries the yaw-rate scale state too.
void linearizeWheelOdometry(const filter::Ekf& predicted, const filter::Measurement& measurement, bool yaw_rate_scale,
                            filter::MeasurementJacobian& jacobian);

// The part of a fix's reported variance (m^2, per axis) that is white from fix to fix: what is left
// after the Gauss-Markov bias' share (bias_std_m^2), and at least a tenth of it however small the
// receiver claims its noise. The bias states take the rest, correlated over minutes.
double gpsWhiteVariance(double reported_variance_m2, double bias_std_m);

void linearizeGpsFix(const filter::Ekf& predicted, const filter::Measurement& measurement,
                     filter::MeasurementJacobian& jacobian);

// The measurement's kVx row holds a ground speed (m/s).
void linearizeGroundSpeed(const filter::Ekf& predicted, const filter::Measurement& measurement,
                          filter::MeasurementJacobian& jacobian);

}  // namespace chair
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_CHAIR_BIASED_SENSOR_MODELS_H
