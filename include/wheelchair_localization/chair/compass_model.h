// The AHRS's absolute yaw as the filter should see it. A compass reads the local field, which a
// building's steel disturbs by several degrees and street furniture by a few, in ways tied to places
// rather than times: its samples are fused with at least a floor, or with the place-to-place deviation
// spread over the distance driven, and inflated where they come closer than the AHRS's own correlation
// time. A disturbance is judged from the compass against the integrated gyro (YawConsistencyGate, with
// the bias' uncertainty) and, with a magnetometer, from the field's magnitude and dip
// (MagneticFieldCheck); a disturbed compass is down-weighted or skipped. ROS-free.
#ifndef WHEELCHAIR_LOCALIZATION_CHAIR_COMPASS_MODEL_H
#define WHEELCHAIR_LOCALIZATION_CHAIR_COMPASS_MODEL_H

#include <cstdint>

#include "wheelchair_localization/chair/magnetic_field_check.h"
#include "wheelchair_localization/chair/yaw_consistency_gate.h"
#include "wheelchair_localization/filter/ekf.h"

namespace wheelchair_localization
{
namespace chair
{

struct CompassOptions
{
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
  // A constant offset of the compass' yaw (rad, one sigma) as a state of the filter (kCompassOffset): the
  // AHRS's mounting (a bracket under the seat, aligned by eye to a degree), the declination's model error
  // (World Magnetic Model, about 0.4 deg) and the AHRS filter's lag behind a gyro bias it has not
  // learnt (0.2 deg/s over a time constant of seconds). Nothing averages it away as the chair drives:
  // without an absolute course (GPS) the heading is never known better than this. 0: no such state.
  double compass_offset_std_rad = 0.0;
};

class CompassModel
{
public:
  explicit CompassModel(const CompassOptions& options);

  // A gyro yaw rate (bias corrected) at time_s, for the disturbance test.
  void addRate(double time_s, double yaw_rate_radps);
  // A magnetometer sample (magnetic_field_check) in the body frame, with the chair's roll and pitch then.
  void addMagneticField(double time_s, const double field_body[3], double roll_rad, double pitch_rad);
  // The measurement's yaw row (index `row`) as it is to be fused; rate_bias_variance: the uncertainty
  // (rad^2/s^2) of the bias left in the rates given to addRate. Returns false when nothing of the
  // measurement is left to fuse.
  bool adjust(const filter::Ekf& predicted, filter::Measurement& measurement, int row, double rate_bias_variance);
  // A first yaw sample that initialises the filter: as uncertain as adjust would make a first sample.
  void initializing(filter::Measurement& measurement, int row) const;

  bool disturbed() const { return yaw_gate_.disturbed(); }
  std::uint64_t disturbances() const { return yaw_gate_.disturbances(); }
  std::uint64_t rateGaps() const { return yaw_gate_.rateGaps(); }
  bool fieldDisturbed() const { return magnetic_field_.disturbed(); }
  std::uint64_t fieldDisturbances() const { return magnetic_field_.disturbances(); }
  std::uint64_t fieldSamples() const { return magnetic_field_samples_; }
  std::uint64_t samplesSkipped() const { return samples_skipped_; }  // skipped or down-weighted
  // Samples stamped with or before the last one (a correlation time or length set): not fused.
  std::uint64_t repeatsSkipped() const { return repeats_skipped_; }
  // After a jump of the clock: the windows start again; what was learnt of the field stays.
  void restartClock();
  void reset() { *this = CompassModel(options_); }
  const CompassOptions& options() const { return options_; }

private:
  // The device's variance raised to the floor (without a correlation length).
  double flooredVariance(double device_variance) const;
  // With a correlation length: the place-to-place deviation's variance (or the floor's, where larger)
  // a sample carries after the chair moved moved_m since the last; 0 without.
  double placeVariance(double moved_m) const;

  CompassOptions options_;
  YawConsistencyGate yaw_gate_;
  MagneticFieldCheck magnetic_field_;
  std::uint64_t magnetic_field_samples_ = 0;
  std::uint64_t samples_skipped_ = 0;
  std::uint64_t repeats_skipped_ = 0;
  double last_sample_time_s_ = -1.0;
};

}  // namespace chair
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_CHAIR_COMPASS_MODEL_H
