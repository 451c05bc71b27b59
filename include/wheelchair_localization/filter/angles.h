#ifndef WHEELCHAIR_LOCALIZATION_FILTER_ANGLES_H
#define WHEELCHAIR_LOCALIZATION_FILTER_ANGLES_H

#include <cmath>

namespace wheelchair_localization
{
namespace filter
{

// Maps any finite angle to [-pi, pi). Uses remainder() rather than a loop so a
// huge input (a corrupt sensor value) costs the same as a small one.
inline double wrapAngle(double angle_rad)
{
  double wrapped = std::remainder(angle_rad, 2.0 * M_PI);
  if (wrapped >= M_PI)
  {
    wrapped -= 2.0 * M_PI;
  }
  return wrapped;
}

}  // namespace filter
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_FILTER_ANGLES_H
