// What ekf_node knows about a wheelchair beyond robot_localization's omnidirectional body (all opt-in;
// none changes the default behaviour). ChairModel hands each measurement to its model: the wheels'
// twist to WheelOdometryModel (no sideways motion, stillness, the gyro's yaw rate preferred; a still
// chair's gyro rates averaged into its zero-velocity updates by StillGyroAverage), the
// compass to CompassModel (floor, correlation, disturbance), the fixes to GpsFixModel (Gauss-Markov
// bias, wander, gate), the Doppler velocity to GroundSpeedModel; the gyro bias, the odometry's scale
// and the GPS bias are states of the filter (bias_states.h, biasStateOptions below), the sensors
// measurements of them (biased_sensor_models.h). It also judges which sensors have fallen silent (and
// degrades) and restates late data (chair_model_late_data.cpp). ROS-free.
#ifndef WHEELCHAIR_LOCALIZATION_CHAIR_CHAIR_MODEL_H
#define WHEELCHAIR_LOCALIZATION_CHAIR_CHAIR_MODEL_H

#include <algorithm>
#include <array>
#include <cstdint>

#include "wheelchair_localization/chair/compass_model.h"
#include "wheelchair_localization/chair/gps_fix_model.h"
#include "wheelchair_localization/chair/ground_speed_model.h"
#include "wheelchair_localization/chair/gyro_bias_options.h"
#include "wheelchair_localization/chair/measurement_rows.h"
#include "wheelchair_localization/chair/odometry_scale_options.h"
#include "wheelchair_localization/chair/still_gyro_average.h"
#include "wheelchair_localization/chair/wheel_odometry_model.h"
#include "wheelchair_localization/filter/measurement_adjuster.h"

namespace wheelchair_localization
{
namespace chair
{

// One options struct per measurement model, and what the model as a whole decides: which inputs are
// the chair's sensors, how late a measurement may be restated, when a sensor counts as lost. Each
// default's datasheet figure or physical argument: docs/defaults.md (a test keeps the two in step).
struct ChairModelOptions
{
  int odometry_sensor_id = -1;  // the wheel odometry (ZUPT detection, constraint)
  int imu_sensor_id = -1;
  int gps_sensor_id = -1;
  // The GPS' velocity (a twist input whose vx, vy are the receiver's ENU velocity): never fused as a
  // body twist; its speed along the chair's heading measures the odometry scale (GroundSpeedModel).
  int gps_velocity_sensor_id = -1;

  WheelOdometryOptions wheels;
  GyroBiasOptions gyro_bias;
  CompassOptions compass;
  GpsFixOptions gps;
  OdometryScaleOptions odometry_scale;

  // A fix reaches the filter after it has moved on (4800 baud, navsat's timer): up to this
  // late (s) it is moved along by the filter's velocity instead of being dropped.
  double gps_latency_limit_s = 0.5;
  // Wheel speeds that reach the filter after it has moved on (an IMU sample with a later stamp came
  // first) are fused at the filter's time up to this lag (s): a chair's speed barely changes in it.
  double odometry_latency_limit_s = 0.1;
  // IMU samples that reach the filter after it has moved on (a loaded machine delivers them in bursts)
  // are fused at the filter's time up to this lag (s), the yaw moved along by the filter's yaw rate:
  // corrected where it stood it would pull the heading back by the turn made meanwhile. At 0.25 s the
  // restated yaw errs by at most 1/2 * 1 rad/s^2 * (0.25 s)^2 = 0.03 rad at the chair's largest yaw
  // acceleration.
  double imu_latency_limit_s = 0.25;

  // A sensor the model relies on that has said nothing for this long (s, in measurement time), or
  // never spoke, is given up on until it speaks again, and the model degrades instead of going
  // blind: without the gyro's yaw rate the wheels' is fused again (prefer_gyro_yaw_rate suspended);
  // without wheel odometry the chair is not known to be still (no zero-velocity updates, no
  // gyro-bias learning); without GPS the map filter carries on with the wheels and the IMU.
  // The IMU and wheel defaults, half a second, are 50 and 25 sample periods of the Orientus at 100 Hz
  // and the encoder board at 50 Hz: longer than a driver held up on a loaded computer delivers
  // nothing (simulated runs at 4x saw a quarter of a second of simulated time), short against a
  // device really lost; predicting the heading through the gap at the last yaw rate errs by at most
  // 1/2 * 1 rad/s^2 * (0.5 s)^2 = 0.13 rad at the chair's largest yaw acceleration, far less in
  // steady turns. The GPS default is three missed 1 Hz fixes.
  double imu_timeout_s = 0.5;
  double odometry_timeout_s = 0.5;
  double gps_timeout_s = 3.0;

  bool any() const
  {
    return wheels.any() || gyro_bias.gyro_bias_estimation || compass.magnetic_disturbance_rejection ||
           compass.compass_offset_std_rad > 0.0 || gps.gps_bias_estimation || odometry_scale.odometry_scale_estimation;
  }
};

struct ChairModelStatus
{
  // Which relied-on sensors are silent past their timeouts (see ChairModelOptions), as of the time asked.
  bool imu_silent = false;       // the wheels' yaw rate is fused (prefer_gyro_yaw_rate suspended)
  bool odometry_silent = false;  // no zero-velocity updates, no gyro-bias learning
  bool gps_silent = false;       // the map filter runs on the wheels and the IMU alone
  std::uint64_t wheel_yaw_rates_fused_for_silent_imu = 0;
  bool stationary = false;
  std::uint64_t zero_velocity_updates = 0;
  // still_gyro_averaging: yaw rates averaged into zero-velocity updates, those dropped as the chair moved
  // off, and a still gyro's noise as used (the larger of the reported and the scatter within stops).
  std::uint64_t still_gyro_samples_averaged = 0;
  std::uint64_t still_gyro_samples_dropped = 0;
  double still_gyro_noise_std_radps = 0.0;
  double gyro_bias_radps[3] = { 0.0, 0.0, 0.0 };
  bool compass_disturbed = false;
  std::uint64_t compass_disturbances = 0;
  bool magnetic_field_disturbed = false;  // magnetic_field_check: the field itself is off
  std::uint64_t magnetic_field_disturbances = 0;
  std::uint64_t magnetic_field_samples = 0;
  std::uint64_t yaw_samples_skipped = 0;  // skipped or down-weighted
  // Compass samples stamped with or before the last one (compass_correlation_time_s): not fused.
  std::uint64_t compass_repeats_skipped = 0;
  std::uint64_t gyro_gaps = 0;  // the compass window restarted after a gap in the gyro's rates
  double gps_bias_m[2] = { 0.0, 0.0 };
  std::uint64_t gps_fixes_gated = 0;
  std::uint64_t gps_fixes_held_as_jumps = 0;  // stepped off the dead reckoning (multipath)
  std::uint64_t gps_fixes_restated = 0;
  std::uint64_t odometry_restated = 0;
  std::uint64_t imu_restated = 0;
  double odometry_scale = 1.0;
  double odometry_scale_std = 0.0;
  double odometry_yaw_rate_scale = 1.0;
  double compass_offset_rad = 0.0;  // the compass offset state (compass_offset_std), and its std
  double compass_offset_std_rad = 0.0;
  double gyro_bias_std_radps[3] = { 0.0, 0.0, 0.0 };
  double gps_bias_std_m[2] = { 0.0, 0.0 };
  double gps_bias_process_std_m = 0.0;    // the Gauss-Markov sigma in use (learnt)
  double doppler_std_mps = 0.0;           // the Doppler velocity's noise in use (learnt)
  std::uint64_t ground_speeds_fused = 0;  // Doppler speeds handed to the filter
};

class ChairModel : public filter::MeasurementAdjuster
{
public:
  explicit ChairModel(const ChairModelOptions& options);

  bool adjust(const filter::Ekf& predicted, filter::Measurement& measurement) override;
  // A first compass sample gets the floor or the place-to-place deviation that adjust gives a first sample.
  void initializing(filter::Measurement& measurement) override;
  bool linearize(const filter::Ekf& predicted, const filter::Measurement& measurement,
                 filter::MeasurementJacobian& jacobian) override;
  void afterUpdate(const filter::Measurement& measurement, const filter::UpdateResult& result) override;
  bool learnedBiasProcess(filter::BiasStateOptions& process) override;
  bool bringForward(const filter::Ekf& filter, filter::Measurement& measurement, double state_time_s) override;
  void reset() override;
  void restartClock() override;
  // A measurement reached the filter's queue at arrival_s (ROS time). A sensor whose messages arrive
  // is alive even while they are late (a loaded machine delivers them in bursts): silence is judged
  // by the later of a sensor's last stamp and its last arrival.
  void noteArrival(const filter::Measurement& measurement, double arrival_s);
  // A magnetometer sample (magnetic_field_check) in the body frame, with the chair's roll and pitch then.
  void addMagneticField(double time_s, const double field_body[3], double roll_rad, double pitch_rad);

  // As of now_s (the node's clock: silence is judged against it).
  ChairModelStatus status(double now_s) const;
  const ChairModelOptions& options() const { return options_; }

private:
  void adjustOdometry(const filter::Ekf& predicted, filter::Measurement& measurement);
  // Whether a gyro yaw rate at time_s is held for the still chair's average (still_gyro_averaging). A rate
  // that shows a turn ends the holding until the wheels next say the chair moved (gyro_saw_motion_).
  bool holdsStillGyro(const filter::Ekf& predicted, double time_s, double rate_radps, double reported_variance);
  bool bringOdometryForward(const filter::Measurement& measurement, double state_time_s);
  bool bringImuForward(const filter::Ekf& filter, filter::Measurement& measurement, double state_time_s);
  // Whether the sensor last spoke within `timeout_s` of now_s (false if it never spoke).
  static bool heardWithin(double last_time_s, double now_s, double timeout_s);
  // For the status: silent past the timeout, or never heard for the timeout since the first measurement.
  bool silentAt(double last_time_s, double now_s, double timeout_s) const;
  // Which relied-on sensor a measurement is from: 0 gyro rates, 1 wheel odometry, 2 GPS, -1 none.
  int reliedOnSensor(const filter::Measurement& measurement) const;
  double heardAt(int sensor) const { return std::max(last_stamp_s_[sensor], last_arrival_s_[sensor]); }

  ChairModelOptions options_;
  // Whether any bias is a state of the filter (gyro_bias_estimation, odometry_scale_estimation,
  // compass_offset_std, gps_bias_estimation).
  bool bias_states_;
  WheelOdometryModel wheels_;
  CompassModel compass_;
  GpsFixModel gps_;
  GroundSpeedModel ground_speed_;
  std::uint64_t odometry_restated_ = 0;
  std::uint64_t imu_restated_ = 0;
  bool zero_velocity_applied_ = false;  // to the measurement being adjusted
  StillGyroAverage still_gyro_;
  int still_gyro_row_ = -1;       // the zero-velocity update's row of the averaged gyro rate (-1: none)
  bool gyro_saw_motion_ = false;  // in this stop, as the wheels still call it
  // The filter's biases and their variances as last seen, for the status.
  filter::BiasVector filter_bias_ = filter::BiasVector::Zero();
  filter::BiasVector filter_bias_variance_ = filter::BiasVector::Zero();
  // The first measurement's time since the start or a clock jump (-inf: none yet).
  double first_measurement_time_s_;
  // Per relied-on sensor (gyro, wheel odometry, GPS; see reliedOnSensor): the last stamp processed and
  // the last arrival noted (-inf: not since the start or a clock jump).
  std::array<double, 3> last_stamp_s_;
  std::array<double, 3> last_arrival_s_;
};

// The filter's bias states for these options: those of gyro_bias_estimation, odometry_scale_estimation
// and gps_bias_estimation that are on (none without). A filter the model adjusts must have them.
filter::BiasStateOptions biasStateOptions(const ChairModelOptions& options);

}  // namespace chair
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_CHAIR_CHAIR_MODEL_H
