#include "wheelchair_localization/chair/multipath_step_detector.h"

#include <algorithm>
#include <cmath>

namespace wheelchair_localization
{
namespace chair
{

namespace
{
// The dead reckoning here is the wheels' raw speed along the filter's heading: the C300's tyre scale
// varies by up to 2 % with load and pressure, and a degree of heading error moves the track 1.7 % of the
// distance sideways; 3 % of the distance (1 sigma, in the plane) holds both.
constexpr double kDeadReckoningErrorPerMetre = 0.03;
}  // namespace

double MultipathStepDetector::changeVariance(const FixAgainstDeadReckoning& earlier,
                                             const FixAgainstDeadReckoning& later)
{
  const double lag_s = later.time_s - earlier.time_s;
  const double dead_reckoning_m = kDeadReckoningErrorPerMetre * std::max(0.0, later.distance_m - earlier.distance_m);
  // Per axis: both fixes' V(1) (white jitter and a second's wander), the wander over the rest of the lag,
  // and half the dead reckoning's planar error variance.
  return 2.0 * later.one_second_variance_m2 + later.wander_rate_m2ps * std::max(0.0, lag_s - 1.0) +
         0.5 * dead_reckoning_m * dead_reckoning_m;
}

double MultipathStepDetector::squaredDistance(const FixAgainstDeadReckoning& earlier,
                                              const FixAgainstDeadReckoning& later, double variance_m2)
{
  const double dx = later.x_m - earlier.x_m, dy = later.y_m - earlier.y_m;
  return (dx * dx + dy * dy) / variance_m2;
}

void MultipathStepDetector::takeAsReference(const FixAgainstDeadReckoning& fix)
{
  reference_ = fix;
  has_reference_ = true;
  holding_since_s_ = -1.0;
}

bool MultipathStepDetector::accept(const FixAgainstDeadReckoning& fix)
{
  if (options_.gps_jump_max_hold_s <= 0.0)
  {
    return true;
  }
  if (!has_reference_ || fix.dead_reckoning_epoch != reference_.dead_reckoning_epoch || fix.time_s < reference_.time_s)
  {
    takeAsReference(fix);
    return true;
  }
  const double gate_squared = options_.gps_jump_gate_sigma * options_.gps_jump_gate_sigma;
  const double reference_variance_m2 = changeVariance(reference_, fix);
  const double from_reference = squaredDistance(reference_, fix, reference_variance_m2);
  bool back = from_reference <= gate_squared;
  if (back && holding_since_s_ >= 0.0)
  {
    // The test against the last fused fix widens as the hold goes on (wander, dead reckoning): a fix that
    // still sits with the held ones, a second or so on, is the reflection still, not the receiver back.
    // Of the two levels, the likelier (2-D normal densities) decides.
    const double held_variance_m2 = changeVariance(last_held_, fix);
    const double from_held = squaredDistance(last_held_, fix, held_variance_m2);
    back = -0.5 * from_reference - std::log(reference_variance_m2) > -0.5 * from_held - std::log(held_variance_m2);
  }
  if (back)
  {
    takeAsReference(fix);
    return true;
  }
  if (holding_since_s_ < 0.0)
  {
    holding_since_s_ = fix.time_s;
  }
  if (fix.time_s - holding_since_s_ >= options_.gps_jump_max_hold_s)
  {
    takeAsReference(fix);  // it stayed: the receiver's own error, for the filter to judge
    return true;
  }
  last_held_ = fix;
  ++held_;
  return false;
}

}  // namespace chair
}  // namespace wheelchair_localization
