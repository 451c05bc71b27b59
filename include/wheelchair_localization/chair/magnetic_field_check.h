// A compass is only as good as the field it reads, and near steel the field changes its strength and
// its dip as well as its direction; the Earth's own changes by far less than a percent over a town.
// With a magnetometer input this learns the local field's magnitude and dip while the compass agrees
// with the gyro (the yaw consistency gate), and calls the compass disturbed while either departs from
// what was learnt by more than its tolerance: a disturbance the gyro cannot reveal, a parked chair's or
// one that bends the field slowly along a corridor, is caught by the field itself. Without a
// magnetometer (many robots publish none) the gate's innovation test works alone. ROS-free.
#ifndef WHEELCHAIR_LOCALIZATION_CHAIR_MAGNETIC_FIELD_CHECK_H
#define WHEELCHAIR_LOCALIZATION_CHAIR_MAGNETIC_FIELD_CHECK_H

#include <cstdint>

namespace wheelchair_localization
{
namespace chair
{

struct MagneticFieldCheckOptions
{
  // A hard- and soft-iron calibrated magnetometer (magcal) reads the field's magnitude to a percent or
  // two as the chair turns; 5% is beyond that, and a steel object that changes the magnitude by 5% bends
  // a horizontal field of 40% of the total (mid-latitudes) by several degrees when it pulls across it.
  double magnitude_tolerance = 0.05;  // relative
  // The dip is judged through the AHRS's roll and pitch (a degree or so while the chair accelerates).
  double dip_tolerance_rad = 0.05;  // 3 deg
  // The reference follows the undisturbed field with this time constant (s), so that the slow change of
  // a drive across town and the magnetometer's temperature drift are learnt, not flagged.
  double learning_time_s = 30.0;
  // Nothing is judged before this much undisturbed field (s) has been seen.
  double min_learning_s = 2.0;
};

class MagneticFieldCheck
{
public:
  explicit MagneticFieldCheck(const MagneticFieldCheckOptions& options) : options_(options) {}

  // A field sample at time_s in the body frame (x forward, y left, z up; any unit), with the chair's
  // roll and pitch then (rad); compass_trusted: the yaw consistency gate accepts the compass.
  void add(double time_s, const double field_body[3], double roll_rad, double pitch_rad, bool compass_trusted);
  // As of the last sample.
  bool disturbed() const { return disturbed_; }
  std::uint64_t disturbances() const { return disturbances_; }  // onsets
  bool learnt() const { return learnt_s_ >= options_.min_learning_s; }
  double referenceMagnitude() const { return magnitude_; }
  double referenceDip() const { return dip_rad_; }
  // After a jump of the clock: keep the reference, forget the time.
  void restartClock() { time_s_ = -1.0; }

private:
  MagneticFieldCheckOptions options_;
  double magnitude_ = 0.0;
  double dip_rad_ = 0.0;
  double learnt_s_ = 0.0;
  double time_s_ = -1.0;
  bool disturbed_ = false;
  std::uint64_t disturbances_ = 0;
};

}  // namespace chair
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_CHAIR_MAGNETIC_FIELD_CHECK_H
