// The filter with bias states: the 15-element part unchanged while no measurement sees a bias, biases
// learnt through measurement jacobians, their processes exact, and the joint estimate consistent.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Cholesky>

#include "wheelchair_localization/filter/angles.h"
#include "wheelchair_localization/filter/ekf.h"
#include "scalar_measurement.h"

using namespace wheelchair_localization::filter;

namespace
{

EkfOptions planarOptions()
{
  EkfOptions options;
  options.two_d_mode = true;
  options.process_noise.covariance_per_s = StateMatrix::Identity() * 1e-4;
  return options;
}

EkfOptions withBias(EkfOptions options, int index, double initial_std, double random_walk = 0.0,
                    double time_constant_s = 0.0)
{
  BiasStateModel& model = options.bias_states.models[index];
  model.enabled = true;
  model.initial_std = initial_std;
  model.random_walk = random_walk;
  model.time_constant_s = time_constant_s;
  return options;
}

StateMatrix diagonalPrior(double variance)
{
  return StateMatrix::Identity() * variance;
}

// A gyro yaw rate: h = vyaw + b_yaw.
MeasurementJacobian gyroJacobian(const Ekf& ekf, const Measurement& measurement)
{
  MeasurementJacobian jacobian = MeasurementJacobian::selection(ekf.state(), measurement);
  jacobian.predicted(0) += ekf.biasState()(kGyroBiasYaw);
  jacobian.bias_jacobian(0, kGyroBiasYaw) = 1.0;
  return jacobian;
}

}  // namespace

TEST(EkfBiasStates, UnmeasuredBiasesLeaveTheFifteenElementsAsWithout)
{
  const EkfOptions plain = planarOptions();
  const EkfOptions augmented = withBias(withBias(plain, kGyroBiasYaw, 0.01, 1e-4), kGpsBiasX, 2.0, 0.0, 60.0);
  Ekf a(plain), b(augmented);
  a.setState(StateVector::Zero(), diagonalPrior(0.5));
  b.setState(StateVector::Zero(), diagonalPrior(0.5));
  for (int step = 0; step < 200; ++step)
  {
    a.predict(0.02);
    b.predict(0.02);
    const Measurement speed = scalarMeasurement(kVx, 1.0, 0.01);
    const Measurement yaw_rate = scalarMeasurement(kVyaw, 0.2, 0.001);
    EXPECT_EQ(a.correct(speed).outcome, b.correct(speed).outcome);
    EXPECT_EQ(a.correct(yaw_rate).outcome, b.correct(yaw_rate).outcome);
    if (step % 50 == 0)
    {
      const Measurement position = scalarMeasurement(kX, 0.02 * step, 1.0);
      a.correct(position);
      b.correct(position);
    }
  }
  EXPECT_LT((a.state() - b.state()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((a.covariance() - b.covariance()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(b.biasState().norm(), 0.0);
  // The Gauss-Markov GPS bias has stayed at its stationary variance, the gyro's walked.
  EXPECT_NEAR(b.biasCovariance()(kGpsBiasX, kGpsBiasX), 4.0, 1e-9);
  EXPECT_NEAR(b.biasCovariance()(kGyroBiasYaw, kGyroBiasYaw), 1e-4 + 1e-8 * 4.0, 1e-12);
}

TEST(EkfBiasStates, GaussMarkovDecaysExactlyOverAnyStep)
{
  const EkfOptions options = withBias(planarOptions(), kGpsBiasY, 3.0, 0.0, 100.0);
  Ekf one_step(options), many_steps(options);
  for (Ekf* ekf : { &one_step, &many_steps })
  {
    ekf->setState(StateVector::Zero(), diagonalPrior(1.0));
    Measurement fix = scalarMeasurement(kY, 2.0, 0.01);
    MeasurementJacobian jacobian = MeasurementJacobian::selection(ekf->state(), fix);
    jacobian.bias_jacobian(0, kGpsBiasY) = 1.0;
    ASSERT_EQ(ekf->correct(fix, &jacobian).outcome, UpdateOutcome::kFused);
  }
  one_step.predict(50.0);
  for (int i = 0; i < 500; ++i)
  {
    many_steps.predict(0.1);
  }
  EXPECT_NEAR(one_step.biasState()(kGpsBiasY), many_steps.biasState()(kGpsBiasY), 1e-12);
  EXPECT_NEAR(one_step.biasCovariance()(kGpsBiasY, kGpsBiasY), many_steps.biasCovariance()(kGpsBiasY, kGpsBiasY), 1e-9);
  EXPECT_GT(one_step.biasState()(kGpsBiasY), 0.0);
}

TEST(EkfBiasStates, ANewBiasProcessHoldsFromTheNextPrediction)
{
  // A Gauss-Markov bias at its stationary variance stays there; given a larger stationary std it grows
  // towards the new one, and which biases are states does not change.
  EkfOptions options = withBias(planarOptions(), kGpsBiasX, 2.0, 0.0, 300.0);
  Ekf ekf(options);
  ekf.setState(StateVector::Zero(), diagonalPrior(1.0));
  ekf.predict(10.0);
  EXPECT_NEAR(ekf.biasCovariance()(kGpsBiasX, kGpsBiasX), 4.0, 1e-9);
  BiasStateOptions process = ekf.biasProcess();
  process.models[kGpsBiasX].initial_std = 10.0;
  process.models[kGpsBiasY].enabled = true;  // ignored: the state layout stays
  process.models[kGpsBiasY].initial_std = 5.0;
  ekf.setBiasProcess(process);
  EXPECT_NEAR(ekf.biasCovariance()(kGpsBiasX, kGpsBiasX), 4.0, 1e-9);  // the estimate is untouched
  ekf.predict(30.0);
  const double phi = std::exp(-30.0 / 300.0);
  EXPECT_NEAR(ekf.biasCovariance()(kGpsBiasX, kGpsBiasX), phi * phi * 4.0 + 100.0 * (1.0 - phi * phi), 1e-9);
  EXPECT_FALSE(ekf.biasProcess().models[kGpsBiasY].enabled);
  EXPECT_LT(ekf.biasCovariance()(kGpsBiasY, kGpsBiasY), 1e-9);
}

TEST(EkfBiasStates, StillChairTeachesTheGyroBias)
{
  Ekf ekf(withBias(planarOptions(), kGyroBiasYaw, 0.01));
  ekf.setState(StateVector::Zero(), diagonalPrior(0.1));
  const double true_bias = 0.004;
  for (int step = 0; step < 500; ++step)
  {
    ekf.predict(0.01);
    ekf.correct(scalarMeasurement(kVyaw, 0.0, 1e-6));  // the wheels: not turning
    const Measurement gyro = scalarMeasurement(kVyaw, true_bias, 1e-5);
    const MeasurementJacobian jacobian = gyroJacobian(ekf, gyro);
    ASSERT_EQ(ekf.correct(gyro, &jacobian).outcome, UpdateOutcome::kFused);
  }
  EXPECT_NEAR(ekf.biasState()(kGyroBiasYaw), true_bias, 3e-4);
  EXPECT_LT(std::sqrt(ekf.biasCovariance()(kGyroBiasYaw, kGyroBiasYaw)), 3e-4);
  EXPECT_NEAR(ekf.state()(kVyaw), 0.0, 1e-3);
}

TEST(EkfBiasStates, HeadingVarianceGrowsWithTheSquareOfTimeFromAnUnknownBias)
{
  // Dead reckoning on the gyro alone: an unknown bias of sigma b turns the heading by b t, so its
  // variance must reach sigma_b^2 t^2; white noise on each sample would give only sigma_b^2 t dt.
  const double bias_std = 0.005;
  Ekf ekf(withBias(planarOptions(), kGyroBiasYaw, bias_std));
  StateMatrix prior = diagonalPrior(1e-6);
  prior(kVyaw, kVyaw) = 1.0;  // the turn rate unknown: the gyro tells rate plus bias, not which is which
  ekf.setState(StateVector::Zero(), prior);
  const double duration_s = 60.0;
  for (int step = 0; step < 6000; ++step)
  {
    ekf.predict(0.01);
    const Measurement gyro = scalarMeasurement(kVyaw, 0.1, 1e-6);
    const MeasurementJacobian jacobian = gyroJacobian(ekf, gyro);
    ekf.correct(gyro, &jacobian);
  }
  const double expected = bias_std * bias_std * duration_s * duration_s;
  EXPECT_GT(ekf.covariance()(kYaw, kYaw), 0.9 * expected);
  EXPECT_LT(ekf.covariance()(kYaw, kYaw), 1.5 * expected);
  // The heading error and the bias are one error: almost fully correlated.
  const AugmentedMatrix& p = ekf.augmentedCovariance();
  const int bias = kStateSize + kGyroBiasYaw;
  const double correlation = p(kYaw, bias) / std::sqrt(p(kYaw, kYaw) * p(bias, bias));
  EXPECT_LT(correlation, -0.95);
}

TEST(EkfBiasStates, PositionFixesTeachTheOdometryScale)
{
  Ekf ekf(withBias(planarOptions(), kOdometryScale, 0.02));
  ekf.setState(StateVector::Zero(), diagonalPrior(0.01));
  const double true_scale_error = 0.015, speed_mps = 1.0;
  for (int step = 1; step <= 6000; ++step)
  {
    ekf.predict(0.02);
    // The wheels read (1 + s) v: h = (1 + s) vx, linearised at the prediction.
    const Measurement wheels = scalarMeasurement(kVx, (1.0 + true_scale_error) * speed_mps, 1e-4);
    MeasurementJacobian jacobian = MeasurementJacobian::selection(ekf.state(), wheels);
    const double s = ekf.biasState()(kOdometryScale), vx = ekf.state()(kVx);
    jacobian.predicted(0) = (1.0 + s) * vx;
    jacobian.state_jacobian(0, kVx) = 1.0 + s;
    jacobian.bias_jacobian(0, kOdometryScale) = vx;
    ASSERT_EQ(ekf.correct(wheels, &jacobian).outcome, UpdateOutcome::kFused);
    if (step % 50 == 0)
    {
      ekf.correct(scalarMeasurement(kX, speed_mps * 0.02 * step, 0.25));
    }
  }
  EXPECT_NEAR(ekf.biasState()(kOdometryScale), true_scale_error, 2e-3);
  EXPECT_NEAR(ekf.state()(kVx), speed_mps, 3e-3);
}

namespace
{

// A consider update (the bias and the pose frozen) of a gyro rate, with or without a vertical speed
// beside it, a row a planar filter drops before the update.
void expectFrozenStatesKeptWith(bool with_out_of_plane_row)
{
  Ekf ekf(withBias(planarOptions(), kGyroBiasYaw, 0.01));
  StateMatrix prior = diagonalPrior(1e-4);
  prior(kVyaw, kVyaw) = 0.01;
  ekf.setState(StateVector::Zero(), prior);
  ekf.predict(0.5);  // yaw now correlated with the yaw rate
  const double yaw_before = ekf.state()(kYaw);
  const AugmentedMatrix before = ekf.augmentedCovariance();
  const int bias = kStateSize + kGyroBiasYaw;
  Measurement gyro = scalarMeasurement(kVyaw, 0.2, 1e-4);
  if (with_out_of_plane_row)
  {
    gyro.state_indices[1] = kVz;
    gyro.values.conservativeResize(2);
    gyro.values(1) = 0.0;
    gyro.covariance = MeasurementMatrix::Identity(2, 2) * 1e-4;
  }
  MeasurementJacobian jacobian = gyroJacobian(ekf, gyro);
  jacobian.freezeBias(kGyroBiasYaw);
  jacobian.freezePose();
  ASSERT_EQ(ekf.correct(gyro, &jacobian).outcome, UpdateOutcome::kFused);
  EXPECT_EQ(ekf.biasState()(kGyroBiasYaw), 0.0);
  EXPECT_EQ(ekf.state()(kYaw), yaw_before);
  EXPECT_NEAR(ekf.augmentedCovariance()(bias, bias), before(bias, bias), 1e-15);
  EXPECT_NEAR(ekf.covariance()(kYaw, kYaw), before(kYaw, kYaw), 1e-15);
  EXPECT_GT(ekf.state()(kVyaw), 0.1);  // the rate moved
  // The rate now carries the bias' uncertainty: a later still moment or compass can separate them.
  EXPECT_LT(ekf.augmentedCovariance()(kVyaw, bias), -1e-5);
  const Eigen::LLT<AugmentedMatrix> llt(ekf.augmentedCovariance());
  EXPECT_EQ(llt.info(), Eigen::Success);
}

}  // namespace

TEST(EkfBiasStates, AFrozenStateKeepsItsEstimateAndVarianceButGainsCorrelation)
{
  expectFrozenStatesKeptWith(false);
}

TEST(EkfBiasStates, AFrozenStateStaysFrozenWhenThePlanarFilterDropsARow)
{
  // The wheels' lateral and vertical speeds (the non-holonomic constraint) sit beside their forward speed;
  // a two_d_mode filter drops the vertical one, and the update may still not move what it froze.
  expectFrozenStatesKeptWith(true);
}

TEST(EkfBiasStates, JacobianRefusedWithoutBiasStatesOrForOtherRows)
{
  Ekf plain(planarOptions());
  plain.setState(StateVector::Zero(), diagonalPrior(1.0));
  const Measurement gyro = scalarMeasurement(kVyaw, 0.1, 1e-4);
  const MeasurementJacobian jacobian = MeasurementJacobian::selection(plain.state(), gyro);
  UpdateResult result = plain.correct(gyro, &jacobian);
  EXPECT_EQ(result.outcome, UpdateOutcome::kRejectedInvalid);
  EXPECT_EQ(result.check, MeasurementCheck::kJacobianMismatch);

  Ekf augmented(withBias(planarOptions(), kGyroBiasYaw, 0.01));
  augmented.setState(StateVector::Zero(), diagonalPrior(1.0));
  Measurement two_rows = scalarMeasurement(kVyaw, 0.1, 1e-4);
  two_rows.state_indices[1] = kVx;
  two_rows.values.conservativeResize(2);
  two_rows.values(1) = 1.0;
  two_rows.covariance = MeasurementMatrix::Identity(2, 2) * 1e-4;
  result = augmented.correct(two_rows, &jacobian);
  EXPECT_EQ(result.check, MeasurementCheck::kJacobianMismatch);
  MeasurementJacobian not_finite = jacobian;
  not_finite.predicted(0) = std::nan("");
  result = augmented.correct(gyro, &not_finite);
  EXPECT_EQ(result.check, MeasurementCheck::kJacobianMismatch);
  EXPECT_EQ(augmented.counters().rejected_invalid, 2u);
  EXPECT_EQ(augmented.counters().fused, 0u);
}

TEST(EkfBiasStates, SetPoseKeepsTheBiasesUncorrelated)
{
  Ekf ekf(withBias(planarOptions(), kGyroBiasYaw, 0.01));
  ekf.setState(StateVector::Zero(), diagonalPrior(0.1));
  for (int step = 0; step < 100; ++step)
  {
    ekf.predict(0.01);
    ekf.correct(scalarMeasurement(kVyaw, 0.0, 1e-6));
    const Measurement gyro = scalarMeasurement(kVyaw, 0.003, 1e-5);
    const MeasurementJacobian jacobian = gyroJacobian(ekf, gyro);
    ekf.correct(gyro, &jacobian);
  }
  const double learnt = ekf.biasState()(kGyroBiasYaw);
  const double learnt_variance = ekf.biasCovariance()(kGyroBiasYaw, kGyroBiasYaw);
  ekf.setState(StateVector::Zero(), diagonalPrior(0.2));
  EXPECT_EQ(ekf.biasState()(kGyroBiasYaw), learnt);
  EXPECT_EQ(ekf.biasCovariance()(kGyroBiasYaw, kGyroBiasYaw), learnt_variance);
  const AugmentedMatrix& p = ekf.augmentedCovariance();
  EXPECT_EQ((p.topRightCorner<kStateSize, kBiasStateSize>().cwiseAbs().maxCoeff()), 0.0);
  ekf.reset();
  EXPECT_EQ(ekf.biasState()(kGyroBiasYaw), 0.0);
  EXPECT_NEAR(ekf.biasCovariance()(kGyroBiasYaw, kGyroBiasYaw), 1e-4, 1e-15);
}

TEST(EkfBiasStates, HeadingAndGyroBiasConsistentOverMonteCarloRuns)
{
  // A chair turning at a steady rate, its gyro biased (drawn from the filter's own prior), a compass
  // once a second: the (yaw, bias) NEES averaged over the runs, a chi-square with 2 x runs degrees of
  // freedom divided by the runs where the filter is consistent. The time-average must lie within its
  // two-sided 95% bounds (averaging over correlated times only narrows it, so they are conservative),
  // and each checked time within the 99.9% bounds (20 times at 95% would fail one in three by chance).
  const int runs = 200;
  const double bounds_95[2] = { 346.48 / runs, 457.31 / runs };  // chi-square(400)
  const double bounds_999[2] = { 313.43 / runs, 499.67 / runs };
  const double bias_std = 0.005, gyro_std = 0.003, compass_std = 0.05, yaw_prior_std = 0.1;
  const double dt_s = 0.01, rate_radps = 0.3, rate_prior_std = 1e-3;
  const int steps = 4000, check_every = 200;
  std::mt19937 random(20261216);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> nees_sum(steps / check_every, 0.0);
  for (int run = 0; run < runs; ++run)
  {
    EkfOptions options = withBias(planarOptions(), kGyroBiasYaw, bias_std);
    options.process_noise.covariance_per_s = StateMatrix::Identity() * 1e-9;
    Ekf ekf(options);
    StateMatrix prior = diagonalPrior(1e-6);
    prior(kYaw, kYaw) = yaw_prior_std * yaw_prior_std;
    prior(kVyaw, kVyaw) = rate_prior_std * rate_prior_std;
    StateVector start = StateVector::Zero();
    start(kVyaw) = rate_radps;
    ekf.setState(start, prior);
    const double bias = bias_std * normal(random);
    double true_yaw = yaw_prior_std * normal(random);
    const double true_rate = rate_radps + rate_prior_std * normal(random);
    for (int step = 1; step <= steps; ++step)
    {
      true_yaw += true_rate * dt_s;
      ekf.predict(dt_s);
      const double rate = true_rate + bias + gyro_std * normal(random);
      const Measurement gyro = scalarMeasurement(kVyaw, rate, gyro_std * gyro_std);
      const MeasurementJacobian jacobian = gyroJacobian(ekf, gyro);
      ekf.correct(gyro, &jacobian);
      if (step % 100 == 0)
      {
        const double compass = wrapAngle(true_yaw + compass_std * normal(random));
        ekf.correct(scalarMeasurement(kYaw, compass, compass_std * compass_std));
      }
      if (step % check_every == 0)
      {
        Eigen::Vector2d error(wrapAngle(ekf.state()(kYaw) - true_yaw), ekf.biasState()(kGyroBiasYaw) - bias);
        const AugmentedMatrix& p = ekf.augmentedCovariance();
        Eigen::Matrix2d covariance;
        covariance << p(kYaw, kYaw), p(kYaw, kStateSize + kGyroBiasYaw), p(kStateSize + kGyroBiasYaw, kYaw),
            p(kStateSize + kGyroBiasYaw, kStateSize + kGyroBiasYaw);
        nees_sum[step / check_every - 1] += error.dot(covariance.ldlt().solve(error));
      }
    }
  }
  double time_average = 0.0;
  for (std::size_t i = 0; i < nees_sum.size(); ++i)
  {
    const double average = nees_sum[i] / runs;
    time_average += average / nees_sum.size();
    EXPECT_GT(average, bounds_999[0]) << "check " << i;
    EXPECT_LT(average, bounds_999[1]) << "check " << i;
  }
  EXPECT_GT(time_average, bounds_95[0]);
  EXPECT_LT(time_average, bounds_95[1]);
}
