// A multipath jump as the fixes show it against the dead reckoning. A reflection off a wall or a van
// adds metres to the fix at once and takes them away again seconds later, while the receiver's own
// error only wanders (GpsErrorProcessEstimator). Against the filter the jump can hide: a fix is fused
// with its reported HDOP-sized white variance, so a 5-8 m jump lies within two of its sigma and the
// innovation gate passes it, and a chain of such jumps over tens of seconds moves the position. The
// difference d = fix - dead reckoning, though, changes over L seconds by the GPS error's change alone,
// with variance 2 V(L) per axis (V learnt at one second, growing by half the wander rate per second),
// plus the dead reckoning's own error over the distance driven. A fix whose d has moved from the last
// fused fix's further than the gate allows is a step: it is held out until d comes back (the
// reflection is gone: within the gate of the last fused fix, and likelier there than with the fixes
// held) or until gps_jump_max_hold_s have passed, when the new level is taken as the receiver's (a
// changed sky) and left to the filter's own gate. ROS-free.
#ifndef WHEELCHAIR_LOCALIZATION_CHAIR_MULTIPATH_STEP_DETECTOR_H
#define WHEELCHAIR_LOCALIZATION_CHAIR_MULTIPATH_STEP_DETECTOR_H

#include <cstdint>

namespace wheelchair_localization
{
namespace chair
{

struct MultipathStepOptions
{
  // Mahalanobis distance (sigma, 2 dof) of a step: 4 as the innovation gate, a false alarm on 1 fix in 3000.
  double gps_jump_gate_sigma = 4.0;
  // A reflector passes in a few to twenty seconds at a walk (a van, a building's corner: 5-20 m); a step
  // that stays half a minute is the receiver's own. 0 turns the test off.
  double gps_jump_max_hold_s = 30.0;
};

// The fix's difference from the dead reckoning and what the fixes have taught about the GPS error.
struct FixAgainstDeadReckoning
{
  double time_s, x_m, y_m;
  double distance_m;              // driven since the dead reckoning started
  unsigned dead_reckoning_epoch;  // changes when the dead reckoning restarts (d jumps by the unknown gap)
  double one_second_variance_m2;  // V(1 s) per axis
  double wander_rate_m2ps;        // 2 sigma^2 / tau
};

class MultipathStepDetector
{
public:
  explicit MultipathStepDetector(const MultipathStepOptions& options) : options_(options) {}

  // true: fuse the fix; false: it is a step off the last fused fix (held out, counted).
  bool accept(const FixAgainstDeadReckoning& fix);
  std::uint64_t held() const { return held_; }

private:
  void takeAsReference(const FixAgainstDeadReckoning& fix);
  // The variance (m^2, per axis) of d's change between two fixes, and the squared distance against it.
  static double changeVariance(const FixAgainstDeadReckoning& earlier, const FixAgainstDeadReckoning& later);
  static double squaredDistance(const FixAgainstDeadReckoning& earlier, const FixAgainstDeadReckoning& later,
                                double variance_m2);

  MultipathStepOptions options_;
  bool has_reference_ = false;
  FixAgainstDeadReckoning reference_{};
  double holding_since_s_ = -1.0;  // the first fix held of the present step, -1 when none
  FixAgainstDeadReckoning last_held_{};
  std::uint64_t held_ = 0;
};

}  // namespace chair
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_CHAIR_MULTIPATH_STEP_DETECTOR_H
