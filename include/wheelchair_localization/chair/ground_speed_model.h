// A receiver's Doppler velocity as a measurement of the chair's speed, and so (through the wheels'
// scale state) of the odometry's scale. It is compared with the chair's only while it drives steadily
// straight (SteadyDrivingDetector): below a walking pace a SiRF receiver's static navigation holds or
// zeroes it, and accelerating or turning the receiver's latency and the antenna's lever arm would
// enter. Its noise is learnt from its component across the chair's heading (DopplerNoiseEstimator).
// ROS-free.
#ifndef WHEELCHAIR_LOCALIZATION_CHAIR_GROUND_SPEED_MODEL_H
#define WHEELCHAIR_LOCALIZATION_CHAIR_GROUND_SPEED_MODEL_H

#include <cstdint>

#include "wheelchair_localization/chair/doppler_noise_estimator.h"
#include "wheelchair_localization/chair/odometry_scale_options.h"
#include "wheelchair_localization/chair/steady_driving_detector.h"
#include "wheelchair_localization/filter/ekf.h"

namespace wheelchair_localization
{
namespace chair
{

class GroundSpeedModel
{
public:
  explicit GroundSpeedModel(const OdometryScaleOptions& options);

  // The wheels' forward speed (m/s) at time_s with the filter's heading then (the steadiness test).
  void addOdometry(double time_s, double forward_speed_mps, double yaw_rad);
  // A receiver's ENU velocity (kVx east, kVy north) becomes one kVx row: the speed along the chair's
  // heading; with doppler_course also a kVy row, the velocity across the heading taken at the predicted
  // heading (linearizeGroundSpeed: a measurement of the heading). Returns false when it is not to be
  // fused (not steady, a repeated epoch, static navigation).
  bool adjust(const filter::Ekf& predicted, filter::Measurement& measurement);

  std::uint64_t fused() const { return fused_; }
  double lastVariance() const { return last_variance_; }  // (m/s)^2, of the last speed fused
  // After a jump of the clock: the steadiness is judged afresh, the learnt noise stays.
  void restartClock();
  void reset() { *this = GroundSpeedModel(options_); }

private:
  OdometryScaleOptions options_;
  SteadyDrivingDetector steady_driving_;
  DopplerNoiseEstimator doppler_noise_;
  double last_time_s_;
  std::uint64_t fused_ = 0;
  double last_variance_ = 0.0;
};

}  // namespace chair
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_CHAIR_GROUND_SPEED_MODEL_H
