// StillGyroAverage, and the wheelchair model averaging a parked chair's gyro into its zero-velocity
// updates (still_gyro_averaging): the bias learnt at the noise the gyro shows, not the one it reports.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "chair_test_support.h"
#include "wheelchair_localization/chair/still_gyro_average.h"

using namespace wheelchair_localization;
using namespace wheelchair_localization::chair_test;
using chair::StillGyroAverage;

TEST(StillGyroAverage, AveragesTheSamplesSinceTheLastTakeAtTheReportedNoiseUntilTheScatterSaysMore)
{
  StillGyroAverage average;
  average.add(0.010, 1e-4);
  average.add(0.012, 1e-4);
  EXPECT_EQ(average.count(), 2);
  EXPECT_DOUBLE_EQ(average.mean(), 0.011);
  EXPECT_FALSE(average.ready());  // one degree of freedom of scatter: too few to weigh the samples by
  EXPECT_DOUBLE_EQ(average.meanVariance(), 0.5e-4);  // the reported noise meanwhile
  average.take();
  EXPECT_EQ(average.count(), 0);
  EXPECT_EQ(average.samplesAveraged(), 2u);
  // The stop's scatter carries on across takes. +-0.1 rad/s from a gyro reporting 0.01: ten degrees of
  // freedom of it give the variance it exceeds one time in ten, the squares over chi-square(10)'s 10 %
  // quantile (4.865).
  double sum = 0.022, sum_of_squares = 0.010 * 0.010 + 0.012 * 0.012;
  for (int i = 0; i < 9; ++i)
  {
    const double rate = i % 2 ? -0.1 : 0.1;
    average.add(rate, 1e-4);
    sum += rate;
    sum_of_squares += rate * rate;
  }
  ASSERT_TRUE(average.ready());
  const double squares = sum_of_squares - sum * sum / 11.0;
  EXPECT_NEAR(average.sampleVariance(), squares / 4.865, 0.01 * squares / 4.865);
  EXPECT_NEAR(average.meanVariance(), average.sampleVariance() / 9.0, 1e-12);
  EXPECT_NEAR(average.mean(), 0.1 / 9.0, 1e-12);
}

TEST(StillGyroAverage, AStopsEndDropsWhatIsHeldAndKeepsItsScatterForTheNextStops)
{
  StillGyroAverage average;
  for (int i = 0; i < 11; ++i)
  {
    average.add(i % 2 ? -0.02 : 0.02, 1e-6);
  }
  const double scatter = average.sampleVariance();
  EXPECT_GT(scatter, 0.02 * 0.02);  // a bound above the scatter of ten degrees of freedom
  average.endStop();
  EXPECT_EQ(average.count(), 0);
  EXPECT_EQ(average.samplesDropped(), 11u);
  // Another stop, another mean: the deviations are about each stop's own mean (a bias that changed
  // between stops is not noise), and the noise learnt in the last stop weighs its first sample.
  average.add(0.5, 1e-6);
  EXPECT_TRUE(average.ready());
  EXPECT_NEAR(average.sampleVariance(), scatter, 1e-12);
  EXPECT_NEAR(average.meanVariance(), scatter, 1e-12);
  // A quieter gyro than reported is trusted only as far as its report.
  StillGyroAverage quiet;
  for (int i = 0; i < 10; ++i)
  {
    quiet.add(0.003, 1e-5);
  }
  EXPECT_FALSE(quiet.ready());  // 9 degrees of freedom
  quiet.add(0.003, 1e-5);
  EXPECT_TRUE(quiet.ready());
  EXPECT_DOUBLE_EQ(quiet.sampleVariance(), 1e-5);
}

namespace
{

struct StillRun
{
  double bias_estimate_radps;
  double bias_std_radps;
  double yaw_rad;
};

// A chair parked for `seconds`: heading known at t = 0, then a gyro reading `bias` plus white noise of
// `noise_std` (reporting 0.0035 rad/s) at 100 Hz, the wheels standing still at 50 Hz.
StillRun park(bool averaging, double bias, double noise_std, double seconds, unsigned seed)
{
  chair::ChairModelOptions options = allOn();
  options.compass.magnetic_disturbance_rejection = false;
  options.gps.gps_bias_estimation = false;
  options.gyro_bias.still_gyro_averaging = averaging;
  filter::FusionScheduler scheduler(filterFor(options), filter::SchedulerOptions());
  chair::ChairModel model(options);
  scheduler.setAdjuster(&model);
  std::mt19937 random(seed);
  std::normal_distribution<double> noise(0.0, noise_std);
  scheduler.enqueue(scalarMeasurement(filter::kYaw, 0.0, 1e-6, 0.0, kImu));
  for (int i = 1; i <= static_cast<int>(seconds * 100.0); ++i)
  {
    const double t = i * 0.01;
    scheduler.enqueue(scalarMeasurement(filter::kVyaw, bias + noise(random), 0.0035 * 0.0035, t, kImu));
    if (i % 2 == 0)
    {
      scheduler.enqueue(twoRows(filter::kVx, 0.0, filter::kVyaw, 0.0, 1e-2, t, kOdometry));
    }
    scheduler.integrateUpTo(t);
  }
  const filter::Ekf& ekf = scheduler.filter();
  return StillRun{ ekf.biasState()(filter::kGyroBiasYaw),
                   std::sqrt(ekf.biasCovariance()(filter::kGyroBiasYaw, filter::kGyroBiasYaw)),
                   ekf.state()(filter::kYaw) };
}

// The mean over `runs` parked chairs of the bias error's square over its variance (1 when the filter's
// uncertainty is honest), and the bias errors' RMS.
void biasConsistency(bool averaging, double noise_std, int runs, double& nees, double& rms_radps)
{
  const double bias = 0.004;
  nees = rms_radps = 0.0;
  for (int run = 0; run < runs; ++run)
  {
    const StillRun still = park(averaging, bias, noise_std, 2.0, 1000u + static_cast<unsigned>(run));
    const double error = still.bias_estimate_radps - bias;
    nees += error * error / (still.bias_std_radps * still.bias_std_radps) / runs;
    rms_radps += error * error / runs;
  }
  rms_radps = std::sqrt(rms_radps);
}

}  // namespace

TEST(StillGyroAveraging, AGyroNoisierThanItsReportIsLearntAtTheNoiseItShows)
{
  // 0.01 rad/s of noise reported as 0.0035 (a chair's frame, another unit than the datasheet's): over
  // 60 two-second stops the bias' error is no larger than the filter says with the averaging (a little
  // smaller: the noise is weighed by its upper bound), and two and a half times larger (the variance
  // six times) one sample at a time.
  double nees_averaged = 0.0, rms_averaged = 0.0, nees_single = 0.0, rms_single = 0.0;
  biasConsistency(true, 0.01, 60, nees_averaged, rms_averaged);
  biasConsistency(false, 0.01, 60, nees_single, rms_single);
  // Two-sided 99% bounds of a mean of 60 chi-square(1) draws: [0.59, 1.54].
  EXPECT_GT(nees_averaged, 0.59);
  EXPECT_LT(nees_averaged, 1.54);
  EXPECT_GT(nees_single, 3.0);
  // Every sample counts: the 148 of the 1.5 s still give 0.01 / sqrt(148) = 8.2e-4; one per wheel
  // message, half of them, sqrt(2) times that.
  EXPECT_LT(rms_averaged, 1.0e-3);
  EXPECT_GT(rms_single, 1.25 * rms_averaged);
}

TEST(StillGyroAveraging, AGyroAsQuietAsItsReportGivesAnHonestBiasEitherWay)
{
  double nees = 0.0, rms = 0.0;
  biasConsistency(true, 0.0035, 60, nees, rms);
  EXPECT_GT(nees, 0.59);
  EXPECT_LT(nees, 1.54);
  const StillRun still = park(true, 0.004, 0.0035, 2.0, 7u);
  EXPECT_LT(std::abs(still.yaw_rad), 0.005);  // the bias learnt, the parked heading stays put
}

namespace
{

// A chair parked for 2 s (parkWithBiasedGyro, a bias of zero), then its wheels silent while the gyro reads
// `rate_radps` for 1 s at 100 Hz.
struct ParkedThenSilentWheels
{
  explicit ParkedThenSilentWheels(double rate_radps)
    : options(withoutCompassOrGps())
    , scheduler(filterFor(options), filter::SchedulerOptions())
    , model(options)
  {
    scheduler.setAdjuster(&model);
    parkWithBiasedGyro(scheduler, 0.0, 2.0);
    yaw_parked_rad = scheduler.filter().state()(filter::kYaw);
    averaged_parked = model.status(2.0).still_gyro_samples_averaged;
    for (int i = 1; i <= 100; ++i)
    {
      const double t = 2.0 + i * 0.01;
      scheduler.enqueue(scalarMeasurement(filter::kVyaw, rate_radps, 0.0035 * 0.0035, t, kImu));
      scheduler.integrateUpTo(t);
    }
  }
  static chair::ChairModelOptions withoutCompassOrGps()
  {
    chair::ChairModelOptions o = allOn();
    o.compass.magnetic_disturbance_rejection = false;
    o.gps.gps_bias_estimation = false;
    return o;
  }
  double turnedRad() const { return scheduler.filter().state()(filter::kYaw) - yaw_parked_rad; }

  chair::ChairModelOptions options;
  filter::FusionScheduler scheduler;
  chair::ChairModel model;
  double yaw_parked_rad = 0.0;
  std::uint64_t averaged_parked = 0;
};

}  // namespace

TEST(StillGyroAveraging, RatesAreHeldOnlyWhileTheWheelsHaveJustSaidTheChairIsStill)
{
  // The gyro reads a turn on the spot at 0.5 rad/s: within a tenth of a second its rates are fused again
  // and the heading follows the turn.
  const ParkedThenSilentWheels chair(0.5);
  EXPECT_GT(chair.averaged_parked, 140u);  // 1.5 s still at 100 Hz, less what is held when it ends
  EXPECT_NEAR(chair.scheduler.filter().state()(filter::kYaw), 0.5, 0.06);
  EXPECT_LE(chair.model.status(3.0).still_gyro_samples_averaged, chair.averaged_parked);
}

TEST(StillGyroAveraging, SilentWheelsStopTheHoldingEvenForATurnTooSlowForTheGyrosOwnTest)
{
  // A turn at 0.01 rad/s: within five sigma of the bias (0.0035 rad/s reported), so only the wheels'
  // silence, 0.1 s on, ends the holding; held on, the heading would stay where it was.
  const ParkedThenSilentWheels chair(0.01);
  // 0.01 rad turned, less the tenth of a second held (0.001 rad).
  EXPECT_NEAR(chair.turnedRad(), 0.009, 0.002);
  EXPECT_EQ(chair.model.status(3.0).still_gyro_samples_averaged, chair.averaged_parked);
}
