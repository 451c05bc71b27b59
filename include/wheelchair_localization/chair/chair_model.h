// What ekf_node knows about a wheelchair beyond robot_localization's
// omnidirectional body (all opt-in; none changes the default behaviour):
// a differential drive cannot move sideways or vertically (pseudo-measurement
// with the wheel odometry), a parked chair is still (zero-velocity updates from
// the encoders), its gyro has a bias (learnt while still), its compass is
// disturbed near steel (yaw consistency gate), and its GPS error is a slowly
// wandering offset (Gauss-Markov bias, innovation gate). The gyro bias, the
// odometry's scale and the GPS bias are states of the filter (bias_states.h,
// biasStateOptions below), the sensors measurements of them (biased_sensor_models.h).
// ROS-free.
#ifndef WHEELCHAIR_LOCALIZATION_CHAIR_CHAIR_MODEL_H
#define WHEELCHAIR_LOCALIZATION_CHAIR_CHAIR_MODEL_H

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>

#include "wheelchair_localization/chair/doppler_noise_estimator.h"
#include "wheelchair_localization/chair/gps_error_process_estimator.h"
#include "wheelchair_localization/chair/magnetic_field_check.h"
#include "wheelchair_localization/chair/measurement_rows.h"
#include "wheelchair_localization/chair/odometry_scale_options.h"
#include "wheelchair_localization/chair/steady_driving_detector.h"
#include "wheelchair_localization/chair/yaw_consistency_gate.h"
#include "wheelchair_localization/chair/zero_velocity_detector.h"
#include "wheelchair_localization/filter/measurement_adjuster.h"

namespace wheelchair_localization
{
namespace chair
{

// Each default's datasheet figure or physical argument: docs/defaults.md (a test keeps the two in step).
struct ChairModelOptions
{
  int odometry_sensor_id = -1;  // the wheel odometry (ZUPT detection, constraint)
  int imu_sensor_id = -1;
  int gps_sensor_id = -1;
  // The GPS' velocity (a twist input whose vx, vy are the receiver's ENU velocity): never fused, its
  // ground speed teaches the odometry scale.
  int gps_velocity_sensor_id = -1;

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

  bool gyro_bias_estimation = false;
  // Orientus datasheet: initial bias < 0.2 deg/s (tripled for a cold or hot start), bias instability
  // 20 deg/h (1e-4 rad/s), which this walk reaches after 40 min.
  double gyro_bias_initial_std_radps = 0.01;
  double gyro_bias_random_walk = 2e-6;  // rad/s per sqrt(s)

  bool magnetic_disturbance_rejection = false;
  double magnetic_disturbance_window_s = 2.0;
  double magnetic_disturbance_threshold = 10.83;  // chi-square, 1 dof, 99.9%
  double magnetic_disturbance_recovery_s = 10.0;
  // rad^2/s, the integrated yaw-rate noise per second: the driver's 0.0035 rad/s per sample at 100 Hz.
  double gyro_noise_density = 1.2e-7;
  // The jitter of successive compass yaws (rad), not their absolute accuracy: what the window test needs
  // (Orientus datasheet: heading 1.0 deg dynamic).
  double compass_yaw_noise_rad = 0.02;
  // How far (rad, one sigma) an undisturbed compass deviates from place to place: buried services, parked
  // cars and street furniture turn the Earth's field by a few degrees outdoors (a car or a lamp post, a
  // dipole of 10-100 A m^2, 3-5 m away adds 0.1-1 uT to a horizontal field of about 20 uT: 0.3-3 deg).
  // Between the ends of a window the compass may change by that much twice over without being
  // disturbed; only what goes beyond it is steel. 3 deg keeps a full +-5 deg swing at 2.4 sigma (below
  // the 3.3 sigma of the 99.9% threshold).
  double compass_local_deviation_std_rad = 0.0524;
  // With a magnetometer input (addMagneticField; needs magnetic_disturbance_rejection): the compass is
  // also taken as disturbed while the field's magnitude or dip departs from the local field learnt while
  // the compass agreed with the gyro (MagneticFieldCheck).
  bool magnetic_field_check = false;
  MagneticFieldCheckOptions magnetic_field;
  // While disturbed the compass yaw is fused with at least this standard deviation (rad), so the
  // gyro carries the heading and the compass only pulls on average; 0 skips it altogether.
  double disturbed_yaw_std_rad = 1.0;  // per sample: at 100 Hz the compass then steers over ~30 s
  // An AHRS's heading errors last about its filter's time constant (s): samples closer than that
  // are not independent, so each is fused with its variance times (this / sample interval).
  double compass_correlation_time_s = 0.0;
  // The field's local deviations (compass_local_deviation_std, or compass_std_floor where larger) belong
  // to places, not times: two compass samples tell about them independently only once the chair has
  // moved on by about this distance (m), and a parked chair's compass repeats the same error however
  // long it stands. With a length, each sample is fused with its device variance (times the correlation
  // time's factor above) plus the local deviation's variance times (this / distance moved since the last
  // sample): the heading learns a deviation's worth per length driven. 0: off (the floor alone).
  double compass_correlation_length_m = 0.0;
  // The compass yaw is fused with at least this standard deviation (rad): what its device reports is its
  // accuracy in a clean field, and a building's steel disturbs it by several degrees in ways a still
  // chair cannot reveal (compass and gyro agree while nothing moves). 0: the device's own.
  double compass_std_floor_rad = 0.0;

  bool gps_bias_estimation = false;
  // BU-353 datasheet: 2.5 m CEP = 2.1 m per axis, nearly all of it correlated over minutes (ionosphere,
  // satellite geometry); 2 sigma^2 / tau = 0.027 m^2/s, the wander rate of the real BU-353 capture in
  // ../shared/data/nmea (0.026 m^2/s over lags of 1-10 s). Its still fixes jitter by 0.1 m; 0.5 m allows
  // for a moving antenna and a street's multipath.
  double gps_bias_time_constant_s = 300.0;
  double gps_bias_std_m = 2.0;
  double gps_white_noise_std_m = 0.5;  // fix-to-fix jitter (the learnt wander rate's prior)
  double gps_innovation_gate_sigma = 4.0;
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

  // The odometry's common scale (and the wheels' yaw-rate scale) as states of the filter, learnt from
  // the GPS fixes and Doppler speeds where there are any; unobserved, they still make the position's
  // covariance grow with the distance driven as a scale error makes the position's error grow.
  bool odometry_scale_estimation = false;
  OdometryScaleOptions odometry_scale;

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

  // The wheels' yaw rate errs beyond the common scale by the wheelbase's error and tyre scrub: the
  // contact patches of the chair's drive tyres are some 5 cm wide against a track of about 0.55 m, so
  // the effective wheelbase is uncertain by a few percent. Learnt only where the
  // wheels' yaw rate is fused.
  double odometry_yaw_rate_scale_initial_std = 0.03;

  bool any() const
  {
    return diff_drive_constraint || prefer_gyro_yaw_rate || zero_velocity_updates || gyro_bias_estimation ||
           magnetic_disturbance_rejection || gps_bias_estimation || odometry_scale_estimation;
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
  double gyro_bias_radps[3] = { 0.0, 0.0, 0.0 };
  bool compass_disturbed = false;
  std::uint64_t compass_disturbances = 0;
  bool magnetic_field_disturbed = false;  // magnetic_field_check: the field itself is off
  std::uint64_t magnetic_field_disturbances = 0;
  std::uint64_t magnetic_field_samples = 0;
  std::uint64_t yaw_samples_skipped = 0;  // skipped or down-weighted
  // Compass samples stamped with or before the last one (compass_correlation_time_s): not fused.
  std::uint64_t compass_repeats_skipped = 0;
  std::uint64_t gyro_gaps = 0;            // the compass window restarted after a gap in the gyro's rates
  double gps_bias_m[2] = { 0.0, 0.0 };
  std::uint64_t gps_fixes_gated = 0;
  std::uint64_t gps_fixes_restated = 0;
  std::uint64_t odometry_restated = 0;
  std::uint64_t imu_restated = 0;
  double odometry_scale = 1.0;
  double odometry_scale_std = 0.0;
  double odometry_yaw_rate_scale = 1.0;
  double gyro_bias_std_radps[3] = { 0.0, 0.0, 0.0 };
  double gps_bias_std_m[2] = { 0.0, 0.0 };
  double gps_bias_process_std_m = 0.0;  // the Gauss-Markov sigma in use (learnt)
  double doppler_std_mps = 0.0;         // the Doppler velocity's noise in use (learnt)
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
  bool bringOdometryForward(const filter::Measurement& measurement, double state_time_s);
  bool bringImuForward(const filter::Ekf& filter, filter::Measurement& measurement, double state_time_s);
  void adjustAngularVelocity(const filter::Ekf& predicted, filter::Measurement& measurement);
  bool adjustGpsBiasState(filter::Measurement& measurement);
  bool adjustGroundSpeed(const filter::Ekf& predicted, filter::Measurement& measurement);
  // Whether the sensor last spoke within `timeout_s` of now_s (false if it never spoke).
  static bool heardWithin(double last_time_s, double now_s, double timeout_s);
  // For the status: silent past the timeout, or never heard for the timeout since the first measurement.
  bool silentAt(double last_time_s, double now_s, double timeout_s) const;
  // Which relied-on sensor a measurement is from: 0 gyro rates, 1 wheel odometry, 2 GPS, -1 none.
  int reliedOnSensor(const filter::Measurement& measurement) const;
  double heardAt(int sensor) const { return std::max(last_stamp_s_[sensor], last_arrival_s_[sensor]); }
  bool adjustOrientation(const filter::Ekf& predicted, filter::Measurement& measurement);
  // The place-to-place deviation's variance a compass sample carries (or the floor's, where larger).
  double compassLocalVariance() const;

  ChairModelOptions options_;
  ZeroVelocityDetector zero_velocity_;
  YawConsistencyGate yaw_gate_;
  MagneticFieldCheck magnetic_field_;
  std::uint64_t magnetic_field_samples_ = 0;
  DopplerNoiseEstimator doppler_noise_;  // the Doppler velocity's own spread
  SteadyDrivingDetector steady_driving_;  // when a ground speed may be fused
  GpsErrorProcessEstimator gps_error_process_;  // how fast the GPS error wanders
  double gps_bias_process_std_m_;  // its Gauss-Markov sigma at the configured tau, as of the last fix
  double last_ground_speed_time_s_;
  std::uint64_t zero_velocity_updates_ = 0;
  std::uint64_t yaw_samples_skipped_ = 0;
  std::uint64_t compass_repeats_skipped_ = 0;
  std::uint64_t gps_fixes_restated_ = 0;
  std::uint64_t odometry_restated_ = 0;
  std::uint64_t imu_restated_ = 0;
  std::uint64_t wheel_yaw_rates_for_silent_imu_ = 0;
  bool gps_pending_ = false;
  bool zero_velocity_applied_ = false;  // to the measurement being adjusted
  // Whether any bias is a state of the filter (gyro_bias_estimation, odometry_scale_estimation,
  // gps_bias_estimation).
  bool bias_states_;
  // The filter's biases and their variances as last seen, for the status.
  filter::BiasVector filter_bias_ = filter::BiasVector::Zero();
  filter::BiasVector filter_bias_variance_ = filter::BiasVector::Zero();
  std::uint64_t gps_fixes_gated_by_filter_ = 0;
  std::uint64_t ground_speeds_fused_ = 0;
  double ground_speed_variance_ = 0.0;  // the last one fused
  double last_compass_time_s_ = -1.0;
  // When each relied-on sensor last spoke (measurement time; -inf: not since the start or a clock jump).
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
