#include "wheelchair_localization/chair/magnetic_field_check.h"

#include <algorithm>
#include <cmath>

namespace wheelchair_localization
{
namespace chair
{

namespace
{
// Samples further apart than this (s) do not count as learning time (a dropout, a paused bag).
constexpr double kMaxSampleGapS = 1.0;
}  // namespace

void MagneticFieldCheck::add(double time_s, const double field_body[3], double roll_rad, double pitch_rad,
                             bool compass_trusted)
{
  // Levelled: rotated by the roll, then the pitch (the body's R = Rz Ry Rx without the yaw).
  const double cr = std::cos(roll_rad), sr = std::sin(roll_rad), cp = std::cos(pitch_rad), sp = std::sin(pitch_rad);
  const double bx = field_body[0], by = field_body[1], bz = field_body[2];
  const double level_x = cp * bx + sp * sr * by + sp * cr * bz;
  const double level_y = cr * by - sr * bz;
  const double level_z = -sp * bx + cp * sr * by + cp * cr * bz;
  const double magnitude = std::sqrt(bx * bx + by * by + bz * bz);
  if (!std::isfinite(magnitude) || magnitude <= 0.0)
  {
    return;  // a dead or saturated magnetometer says nothing about the field
  }
  // Positive downward, as geomagnetic dip is quoted (z is up).
  const double dip_rad = std::atan2(-level_z, std::hypot(level_x, level_y));
  const double dt_s = time_s_ < 0.0 ? 0.0 : std::min(std::max(time_s - time_s_, 0.0), kMaxSampleGapS);
  time_s_ = std::max(time_s_, time_s);

  const bool was_disturbed = disturbed_;
  if (learnt())
  {
    disturbed_ = std::abs(magnitude / magnitude_ - 1.0) > options_.magnitude_tolerance ||
                 std::abs(dip_rad - dip_rad_) > options_.dip_tolerance_rad;
    disturbances_ += disturbed_ && !was_disturbed ? 1 : 0;
  }
  if (!compass_trusted || disturbed_)
  {
    return;
  }
  if (learnt_s_ <= 0.0)
  {
    magnitude_ = magnitude;
    dip_rad_ = dip_rad;
  }
  else
  {
    // A running mean while learning starts, then an exponential one over learning_time_s.
    const double weight = dt_s / std::max(std::min(learnt_s_ + dt_s, options_.learning_time_s), 1e-9);
    magnitude_ += weight * (magnitude - magnitude_);
    dip_rad_ += weight * (dip_rad - dip_rad_);
  }
  learnt_s_ += dt_s > 0.0 ? dt_s : 1e-9;
}

}  // namespace chair
}  // namespace wheelchair_localization
