#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "wheelchair_localization/filter/angles.h"
#include "wheelchair_localization/filter/motion_model.h"

using namespace wheelchair_localization::filter;

TEST(MotionModel, StraightLineAlongHeading)
{
  StateVector x = StateVector::Zero();
  x(kVx) = 1.5;
  x(kYaw) = M_PI / 2.0;
  const StateVector next = predictState(x, 2.0);
  EXPECT_NEAR(next(kX), 0.0, 1e-12);
  EXPECT_NEAR(next(kY), 3.0, 1e-12);
  EXPECT_NEAR(next(kVx), 1.5, 1e-12);
}

TEST(MotionModel, ConstantAcceleration)
{
  StateVector x = StateVector::Zero();
  x(kAx) = 1.0;
  x(kVx) = 0.5;
  const StateVector next = predictState(x, 2.0);
  EXPECT_NEAR(next(kX), 0.5 * 2.0 + 0.5 * 1.0 * 4.0, 1e-12);
  EXPECT_NEAR(next(kVx), 2.5, 1e-12);
}

TEST(MotionModel, PitchedBodyClimbs)
{
  StateVector x = StateVector::Zero();
  x(kPitch) = -M_PI / 6.0;  // nose up in ROS's right-handed FLU convention
  x(kVx) = 2.0;
  const StateVector next = predictState(x, 1.0);
  EXPECT_NEAR(next(kX), 2.0 * std::cos(M_PI / 6.0), 1e-12);
  EXPECT_NEAR(next(kZ), 2.0 * std::sin(M_PI / 6.0), 1e-12);
}

TEST(MotionModel, YawRateIntegratesAndWraps)
{
  StateVector x = StateVector::Zero();
  x(kYaw) = 3.1;
  x(kVyaw) = 1.0;
  const StateVector next = predictState(x, 0.1);
  EXPECT_NEAR(next(kYaw), 3.2 - 2.0 * M_PI, 1e-12);
}

TEST(MotionModel, RolledBodyTurnsYawRateIntoPitchRate)
{
  StateVector x = StateVector::Zero();
  x(kRoll) = M_PI / 2.0;
  x(kVyaw) = 0.2;  // body z is horizontal when rolled 90 degrees
  const StateVector next = predictState(x, 1.0);
  EXPECT_NEAR(next(kPitch), -0.2, 1e-9);
  EXPECT_NEAR(next(kYaw), 0.0, 1e-9);
}

TEST(MotionModel, JacobianMatchesFiniteDifferences)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial)
  {
    StateVector x;
    for (int i = 0; i < kStateSize; ++i)
    {
      x(i) = value(rng);
    }
    const double dt = 0.1 + 0.05 * trial / 50.0;
    const StateMatrix analytic = transitionJacobian(x, dt);
    const double h = 1e-6;
    for (int j = 0; j < kStateSize; ++j)
    {
      StateVector plus = x, minus = x;
      plus(j) += h;
      minus(j) -= h;
      StateVector column = (predictState(plus, dt) - predictState(minus, dt)) / (2.0 * h);
      for (int i = kRoll; i <= kYaw; ++i)
      {
        column(i) = wrapAngle(column(i) * 2.0 * h) / (2.0 * h);
      }
      for (int i = 0; i < kStateSize; ++i)
      {
        EXPECT_NEAR(analytic(i, j), column(i), 1e-6) << "d f" << i << " / d x" << j << " trial " << trial;
      }
    }
  }
}

TEST(MotionModel, StructuredPropagationEqualsDenseProduct)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial)
  {
    StateVector x;
    StateMatrix a;
    for (int i = 0; i < kStateSize; ++i)
    {
      x(i) = value(rng);
      for (int j = 0; j < kStateSize; ++j)
      {
        a(i, j) = value(rng);
      }
    }
    const StateMatrix p = a * a.transpose();
    const StateMatrix f = transitionJacobian(x, 0.05);
    const StateMatrix dense = f * p * f.transpose();
    EXPECT_LT((propagateCovariance(transitionBlocks(x, 0.05), p) - dense).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Angles, WrapsIntoHalfOpenRange)
{
  EXPECT_NEAR(wrapAngle(3.0 * M_PI), -M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(-M_PI), -M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(M_PI), -M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(0.5), 0.5, 1e-15);
  EXPECT_NEAR(wrapAngle(1e9), std::remainder(1e9, 2.0 * M_PI), 1e-6);
}
