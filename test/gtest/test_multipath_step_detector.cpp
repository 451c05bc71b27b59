// Multipath jumps as the fixes show them against the dead reckoning: held while the reflection lasts,
// never taken for a receiver's wander however fast it wanders, and a step that stays taken after the hold.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "wheelchair_localization/chair/gps_error_process_estimator.h"
#include "wheelchair_localization/chair/multipath_step_detector.h"

using wheelchair_localization::chair::FixAgainstDeadReckoning;
using wheelchair_localization::chair::GpsErrorProcessEstimator;
using wheelchair_localization::chair::GpsErrorProcessOptions;
using wheelchair_localization::chair::MultipathStepDetector;
using wheelchair_localization::chair::MultipathStepOptions;

namespace
{

// A chair driving a 30 m square at 1.5 m/s (wheels at 50 Hz, a fix each second) whose GPS error is a
// Gauss-Markov process plus white jitter, and from `jump_from_s` on, for `jump_s`, 6 m east more.
class DrivingWithAReceiver
{
public:
  DrivingWithAReceiver(double std_m, double tau_s, double white_m, unsigned seed,
                       const MultipathStepOptions& options = MultipathStepOptions())
    : estimator_(GpsErrorProcessOptions(), 0.5, 2.0, 300.0)
    , detector_(options)
    , random_(seed)
    , std_m_(std_m)
    , tau_s_(tau_s)
    , white_m_(white_m)
  {
    error_x_ = std_m * unit_(random_);
    error_y_ = std_m * unit_(random_);
  }

  // One second of driving and its fix: true when the fix is to be fused.
  bool nextSecond(double jump_east_m = 0.0)
  {
    for (int k = 0; k < 50; ++k)
    {
      t_s_ += 0.02;
      if (std::fmod(t_s_ + 1e-9, 20.0) < 0.02)
      {
        yaw_ += M_PI / 2.0;
      }
      x_ += 1.5 * 0.02 * std::cos(yaw_);
      y_ += 1.5 * 0.02 * std::sin(yaw_);
      estimator_.addOdometry(t_s_, 1.5, yaw_);
    }
    const double phi = std::exp(-1.0 / tau_s_), drive = std_m_ * std::sqrt(1.0 - phi * phi);
    error_x_ = phi * error_x_ + drive * unit_(random_);
    error_y_ = phi * error_y_ + drive * unit_(random_);
    FixAgainstDeadReckoning difference;
    const bool compared = estimator_.compare(t_s_, x_ + error_x_ + jump_east_m + white_m_ * unit_(random_),
                                             y_ + error_y_ + white_m_ * unit_(random_), difference);
    EXPECT_TRUE(compared);
    const bool fused = detector_.accept(difference);
    estimator_.learn(difference);  // as GpsFixModel does
    return fused;
  }

  const MultipathStepDetector& detector() const { return detector_; }
  GpsErrorProcessEstimator& estimator() { return estimator_; }

private:
  GpsErrorProcessEstimator estimator_;
  MultipathStepDetector detector_;
  std::mt19937 random_;
  std::normal_distribution<double> unit_{ 0.0, 1.0 };
  double std_m_, tau_s_, white_m_;
  double error_x_ = 0.0, error_y_ = 0.0, t_s_ = 0.0, x_ = 0.0, y_ = 0.0, yaw_ = 0.0;
};

// The fixes held over `seconds` of driving with a reflection of jump_m east for [from_s, from_s + for_s).
struct HeldFixes
{
  int before = 0, inside = 0, after = 0;
};
HeldFixes driveThroughAReflection(DrivingWithAReceiver& chair, int seconds, int from_s, int for_s, double jump_m)
{
  HeldFixes held;
  for (int second = 0; second < seconds; ++second)
  {
    const bool reflected = second >= from_s && second < from_s + for_s;
    const int not_fused = chair.nextSecond(reflected ? jump_m : 0.0) ? 0 : 1;
    (reflected ? held.inside : second < from_s ? held.before : held.after) += not_fused;
  }
  return held;
}

}  // namespace

TEST(MultipathStepDetector, AReflectionIsHeldWhileItLasts)
{
  // The BU-353's open sky (2 m over 5 minutes, 0.3 m jitter); a 6 m reflection for 12 s at minute 5.
  for (unsigned seed : { 1u, 2u, 3u })
  {
    DrivingWithAReceiver chair(2.0, 300.0, 0.3, seed);
    const HeldFixes held = driveThroughAReflection(chair, 900, 300, 12, 6.0);
    EXPECT_EQ(held.inside, 12) << seed;
    EXPECT_LE(held.before + held.after, 1) << seed;
    EXPECT_EQ(chair.detector().held(), static_cast<std::uint64_t>(held.before + held.inside + held.after));
  }
}

TEST(MultipathStepDetector, AReflectionIsNotTakenForTheReceiverAsTheTestWidens)
{
  // A receiver wandering at 0.13 m^2/s (2 m over a minute): 7 s into a hold, a 5 m step is within the
  // widened gate of the last fused fix, but it sits with the fixes held a second before, where it is far
  // likelier: the whole 25 s reflection is held, and the fixes after it are fused.
  for (unsigned seed : { 9u, 10u, 11u })
  {
    DrivingWithAReceiver chair(2.0, 60.0, 0.5, seed);
    const HeldFixes held = driveThroughAReflection(chair, 400, 300, 25, 5.0);
    EXPECT_EQ(held.inside, 25) << seed;
    EXPECT_EQ(held.after, 0) << seed;
  }
}

TEST(MultipathStepDetector, AFastWanderIsNotTakenForJumps)
{
  // The fastest receiver of the randomized worlds (5 m over 30 s) with 1 m of jitter, for half an hour:
  // its wander, learnt, widens the test; at most a false alarm now and then (1 in 3000 fixes at 4 sigma).
  for (unsigned seed : { 4u, 5u })
  {
    DrivingWithAReceiver chair(5.0, 30.0, 1.0, seed);
    int held = 0;
    for (int second = 0; second < 1800; ++second)
    {
      held += chair.nextSecond() ? 0 : 1;
    }
    EXPECT_LE(held, 4) << seed;
  }
}

TEST(MultipathStepDetector, AStepThatStaysIsTheReceiversAfterTheHold)
{
  MultipathStepOptions options;
  options.gps_jump_max_hold_s = 20.0;
  DrivingWithAReceiver chair(2.0, 300.0, 0.3, 6, options);
  for (int second = 0; second < 120; ++second)
  {
    chair.nextSecond();
  }
  const std::uint64_t before = chair.detector().held();
  int held = 0;
  for (int second = 0; second < 120; ++second)
  {
    held += chair.nextSecond(6.0) ? 0 : 1;
  }
  // Held from its first fix for 20 s, then taken as the new level (the filter's own gate judges it).
  EXPECT_EQ(held, 20);
  EXPECT_EQ(chair.detector().held() - before, 20u);
}

TEST(MultipathStepDetector, OffOrAfterTheDeadReckoningRestartsEveryFixIsFused)
{
  MultipathStepOptions off;
  off.gps_jump_max_hold_s = 0.0;
  DrivingWithAReceiver chair(2.0, 300.0, 0.3, 7, off);
  for (int second = 0; second < 60; ++second)
  {
    EXPECT_TRUE(chair.nextSecond(second >= 30 && second < 40 ? 6.0 : 0.0));
  }
  // A restart of the dead reckoning (a clock jump) moves d by whatever the chair did meanwhile: the
  // first fix after it is the new reference, not a step.
  DrivingWithAReceiver restarted(2.0, 300.0, 0.3, 8);
  for (int second = 0; second < 60; ++second)
  {
    restarted.nextSecond();
  }
  restarted.estimator().restartClock();
  EXPECT_TRUE(restarted.nextSecond(6.0));  // the wheels' first message after the restart starts anew
  EXPECT_TRUE(restarted.nextSecond(6.0));
  EXPECT_EQ(restarted.detector().held(), 0u);
}
