// The receiver's error as the chair itself measures it: the Doppler velocity's noise from its spread
// across the heading, and the position error's wander rate from the fixes against the dead reckoning.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "wheelchair_localization/chair/doppler_noise_estimator.h"
#include "wheelchair_localization/chair/gps_error_process_estimator.h"

using wheelchair_localization::chair::DopplerNoiseEstimator;
using wheelchair_localization::chair::GpsErrorProcessEstimator;
using wheelchair_localization::chair::GpsErrorProcessOptions;

TEST(DopplerNoiseEstimator, AReceiverNoisierThanItReportsIsSeen)
{
  std::mt19937 random(11);
  std::normal_distribution<double> noise(0.0, 0.3);
  DopplerNoiseEstimator estimator;
  EXPECT_DOUBLE_EQ(estimator.variance(0.01), 0.01);  // nothing seen: the reported 0.1 m/s
  for (int i = 0; i < 200; ++i)
  {
    estimator.addCrossTrack(noise(random));
  }
  EXPECT_NEAR(std::sqrt(estimator.variance(0.01)), 0.3, 0.06);
  estimator.reset();
  EXPECT_DOUBLE_EQ(estimator.variance(0.01), 0.01);
}

TEST(DopplerNoiseEstimator, TheSpreadIsTrustedOnlyOnceTenSamplesAreIn)
{
  DopplerNoiseEstimator estimator;
  int samples = 0;
  while (!estimator.learnt() && samples < 100)  // bounded: a spread never trusted fails, not hangs
  {
    estimator.addCrossTrack(samples % 2 == 0 ? 0.3 : -0.3);
    ++samples;
  }
  EXPECT_EQ(samples, 12);  // ten samples' worth, the older ones faded over 30
  // Few samples: their mean square raised by n / (n - 2), above the 0.09 they show.
  EXPECT_GT(estimator.variance(0.01), 0.09 * 1.2);
  EXPECT_LT(estimator.variance(0.01), 0.09 * 1.3);
}

TEST(DopplerNoiseEstimator, NeverBelowTheReportedNoise)
{
  std::mt19937 random(12);
  std::normal_distribution<double> noise(0.0, 0.02);
  DopplerNoiseEstimator estimator;
  for (int i = 0; i < 200; ++i)
  {
    estimator.addCrossTrack(noise(random));
  }
  EXPECT_DOUBLE_EQ(estimator.variance(0.01), 0.01);
}

namespace
{

// A chair driving a 30 m square at 1.5 m/s (the wheels at 50 Hz, a fix each second) whose GPS error
// is a Gauss-Markov process (std_m, tau_s) plus white jitter; the estimator's wander rate after it.
double learntRate(double std_m, double tau_s, double white_m, double minutes, unsigned seed)
{
  GpsErrorProcessEstimator estimator(GpsErrorProcessOptions(), 0.5, 2.0, 300.0);
  std::mt19937 random(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  double error_x = std_m * unit(random), error_y = std_m * unit(random);
  double x = 0.0, y = 0.0, yaw = 0.0;
  const double dt = 0.02;
  for (int i = 1; i <= static_cast<int>(minutes * 60.0 / dt); ++i)
  {
    const double t = i * dt;
    if (std::fmod(t, 20.0) < dt)
    {
      yaw += M_PI / 2.0;  // a corner (the heading turns at once: the dead reckoning has it from the gyro)
    }
    x += 1.5 * dt * std::cos(yaw);
    y += 1.5 * dt * std::sin(yaw);
    estimator.addOdometry(t, 1.5, yaw);
    if (i % 50 == 0)
    {
      const double phi = std::exp(-1.0 / tau_s), drive = std_m * std::sqrt(1.0 - phi * phi);
      error_x = phi * error_x + drive * unit(random);
      error_y = phi * error_y + drive * unit(random);
      estimator.addFix(t, x + error_x + white_m * unit(random), y + error_y + white_m * unit(random));
    }
  }
  return estimator.wanderRate();
}

}  // namespace

TEST(GpsErrorProcessEstimator, AReceiverAsSteadyAsConfiguredKeepsTheConfiguredProcess)
{
  // 1 m over 15 minutes wanders slower than the configured 2 m over 5: the configured rate stays.
  const double configured = 2.0 * 2.0 * 2.0 / 300.0;
  EXPECT_DOUBLE_EQ(learntRate(1.0, 900.0, 0.5, 15.0, 1), configured);
}

TEST(GpsErrorProcessEstimator, AFastWanderIsLearntWhileTheChairDrives)
{
  // 4 m over 50 s: 2 sigma^2 / tau = 0.64 m^2/s, twenty times the configured rate. Over a 10 s lag the
  // Gauss-Markov slope is already a little flatter (1 - exp(-L/tau) < L/tau), so a little less is seen.
  const double truth = 2.0 * 4.0 * 4.0 / 50.0;
  for (unsigned seed : { 2u, 3u, 4u })
  {
    const double rate = learntRate(4.0, 50.0, 0.7, 15.0, seed);
    EXPECT_GT(rate, 0.5 * truth) << seed;
    EXPECT_LT(rate, 1.5 * truth) << seed;
  }
}

TEST(GpsErrorProcessEstimator, AGapInTheOdometryRestartsTheDeadReckoning)
{
  // Fixes across a 5 s gap in the wheels' messages would compare a dead reckoning that missed the chair's
  // motion: the comparison restarts instead, and no wander is seen in a GPS that has none.
  GpsErrorProcessEstimator estimator(GpsErrorProcessOptions(), 0.5, 2.0, 300.0);
  const double configured = estimator.configuredWanderRate();
  double x = 0.0;
  for (int second = 1; second <= 600; ++second)
  {
    const bool gap = second % 60 >= 55;  // the wheels silent for 5 s each minute while the chair drives on
    for (int k = 1; k <= 50; ++k)
    {
      const double t = second - 1 + k * 0.02;
      x += 1.5 * 0.02;
      if (!gap)
      {
        estimator.addOdometry(t, 1.5, 0.0);
      }
    }
    estimator.addFix(second, x, 0.0);
  }
  EXPECT_DOUBLE_EQ(estimator.wanderRate(), configured);
}
