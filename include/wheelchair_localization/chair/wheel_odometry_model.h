// The wheel odometry of a differential drive as the filter should see it: a chair cannot move sideways
// or vertically (a pseudo-measurement with each twist), a parked chair is still (zero-velocity updates
// from the encoders, which count nothing when the wheels stand, unlike a vibrating IMU), and the wheels'
// yaw rate carries the wheelbase error and tyre scrub of every turn, so a gyro's is preferred while
// there is one. ROS-free.
#ifndef WHEELCHAIR_LOCALIZATION_CHAIR_WHEEL_ODOMETRY_MODEL_H
#define WHEELCHAIR_LOCALIZATION_CHAIR_WHEEL_ODOMETRY_MODEL_H

#include <cstdint>

#include "wheelchair_localization/chair/zero_velocity_detector.h"
#include "wheelchair_localization/filter/measurement.h"

namespace wheelchair_localization
{
namespace chair
{

struct WheelOdometryOptions
{
  bool diff_drive_constraint = false;
  double lateral_velocity_variance = 1e-4;  // (m/s)^2 of vy = vz = 0: tyres creep ~1 cm/s sideways in a turn

  // The wheels' yaw rate carries the wheelbase error and tyre scrub in every turn; with a gyro
  // fused, drop it (it still tells the zero-velocity detector that the chair turns on the spot).
  bool prefer_gyro_yaw_rate = false;

  bool zero_velocity_updates = false;
  // One H1 count (pi * 0.1245 m / 128 = 3.05 mm) per window is the slowest motion the encoders can see.
  double zero_velocity_window_s = 0.5;
  double zero_velocity_speed_mps = 0.005;
  double zero_velocity_yaw_rate_radps = 0.003;
  double zero_velocity_variance = 1e-6;  // (m/s)^2 and (rad/s)^2 while still

  bool any() const { return diff_drive_constraint || prefer_gyro_yaw_rate || zero_velocity_updates; }
};

class WheelOdometryModel
{
public:
  explicit WheelOdometryModel(const WheelOdometryOptions& options);

  // A wheel-odometry twist (it has a kVx row). gyro_heard: a gyro spoke within its timeout, so its yaw
  // rate may replace the wheels'. still_gate_sigma: the Mahalanobis gate of a zero-velocity update
  // (stillness is known only up to the wheels' last message; see ChairModel). Returns whether the
  // twist became a zero-velocity update.
  bool adjust(filter::Measurement& measurement, bool gyro_heard, double still_gate_sigma);

  bool stationary() const { return zero_velocity_.stationary(); }
  std::uint64_t zeroVelocityUpdates() const { return zero_velocity_updates_; }
  std::uint64_t wheelYawRatesForSilentGyro() const { return wheel_yaw_rates_for_silent_gyro_; }
  // A gap in the wheels' stamps, or a jump of the clock: stillness must be seen again for a whole window.
  void restartClock() { zero_velocity_.forget(); }
  void reset() { *this = WheelOdometryModel(options_); }
  const WheelOdometryOptions& options() const { return options_; }

private:
  WheelOdometryOptions options_;
  ZeroVelocityDetector zero_velocity_;
  std::uint64_t zero_velocity_updates_ = 0;
  std::uint64_t wheel_yaw_rates_for_silent_gyro_ = 0;
};

}  // namespace chair
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_CHAIR_WHEEL_ODOMETRY_MODEL_H
