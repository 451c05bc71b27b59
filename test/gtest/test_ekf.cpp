#include <gtest/gtest.h>

#include <limits>

#include <Eigen/Cholesky>

#include "wheelchair_localization/filter/ekf.h"
#include "wheelchair_localization/filter/process_noise.h"
#include "scalar_measurement.h"

using namespace wheelchair_localization::filter;

namespace
{

Measurement scalar(int index, double value, double variance, double threshold = std::numeric_limits<double>::max())
{
  return scalarMeasurement(index, value, variance, 0.0, 0, threshold);
}

Ekf initializedFilter(bool two_d_mode = false)
{
  EkfOptions options;
  options.two_d_mode = two_d_mode;
  options.process_noise.covariance_per_s = StateMatrix::Identity() * 0.01;
  Ekf ekf(options);
  StateMatrix p = StateMatrix::Identity();
  p(kX, kX) = 4.0;
  ekf.setState(StateVector::Zero(), p);
  return ekf;
}

bool isSymmetricPositiveDefinite(const StateMatrix& p)
{
  return (p - p.transpose()).cwiseAbs().maxCoeff() < 1e-12 && Eigen::LLT<StateMatrix>(p).info() == Eigen::Success;
}

}  // namespace

TEST(Ekf, FirstMeasurementInitializesMeasuredStatesOnly)
{
  EkfOptions options;
  options.initial_state(kY) = 7.0;
  Ekf ekf(options);
  EXPECT_FALSE(ekf.isInitialized());
  const UpdateResult result = ekf.correct(scalar(kVx, 1.25, 0.04));
  EXPECT_EQ(result.outcome, UpdateOutcome::kInitialized);
  EXPECT_TRUE(ekf.isInitialized());
  EXPECT_DOUBLE_EQ(ekf.state()(kVx), 1.25);
  EXPECT_DOUBLE_EQ(ekf.state()(kY), 7.0);
  EXPECT_DOUBLE_EQ(ekf.covariance()(kVx, kVx), 0.04);
}

TEST(Ekf, CorrectionPullsByKalmanGain)
{
  Ekf ekf = initializedFilter();
  const UpdateResult result = ekf.correct(scalar(kX, 10.0, 1.0));
  EXPECT_EQ(result.outcome, UpdateOutcome::kFused);
  EXPECT_NEAR(result.squared_mahalanobis, 20.0, 1e-12);
  // K = 4 / (4 + 1) = 0.8
  EXPECT_NEAR(ekf.state()(kX), 8.0, 1e-12);
  EXPECT_NEAR(ekf.covariance()(kX, kX), 0.8, 1e-12);
  EXPECT_EQ(ekf.counters().fused, 1u);
}

TEST(Ekf, PredictionMovesStateAndGrowsCovarianceByQdt)
{
  Ekf ekf = initializedFilter();
  StateVector x = StateVector::Zero();
  x(kVx) = 2.0;
  StateMatrix p = StateMatrix::Identity() * 0.1;
  ekf.setState(x, p);
  ekf.predict(0.5);
  EXPECT_NEAR(ekf.state()(kX), 1.0, 1e-12);
  // P_xx = P_xx + dt^2 P_vxvx + (dt^2/2)^2 P_axax + q dt = 0.1 + 0.025 + 0.0015625 + 0.005
  EXPECT_NEAR(ekf.covariance()(kX, kX), 0.1315625, 1e-12);
  // P_x,vx = dt P_vxvx + (dt^2/2) dt P_axax = 0.05 + 0.00625
  EXPECT_NEAR(ekf.covariance()(kX, kVx), 0.05625, 1e-12);
}

TEST(Ekf, MahalanobisGateRejectsOutlierAndKeepsState)
{
  Ekf ekf = initializedFilter();
  // d^2 = 100 / 5 = 20 > 4^2? No: 20 > 16 with threshold 4 -> rejected.
  const UpdateResult rejected = ekf.correct(scalar(kX, 10.0, 1.0, 4.0));
  EXPECT_EQ(rejected.outcome, UpdateOutcome::kRejectedByGate);
  EXPECT_DOUBLE_EQ(ekf.state()(kX), 0.0);
  EXPECT_EQ(ekf.counters().rejected_by_gate, 1u);
  const UpdateResult accepted = ekf.correct(scalar(kX, 10.0, 1.0, 5.0));
  EXPECT_EQ(accepted.outcome, UpdateOutcome::kFused);
}

TEST(Ekf, YawUpdateAcrossPiWraps)
{
  Ekf ekf = initializedFilter();
  StateVector x = StateVector::Zero();
  x(kYaw) = 3.1;
  ekf.setState(x, StateMatrix::Identity());
  ekf.correct(scalar(kYaw, -3.1, 1.0));
  // Halfway between 3.1 and -3.1 the short way round is pi, not 0.
  EXPECT_NEAR(std::fabs(ekf.state()(kYaw)), M_PI, 1e-9);
}

TEST(Ekf, TwoDModePinsOutOfPlaneStates)
{
  Ekf ekf = initializedFilter(true);
  ekf.correct(scalar(kZ, 5.0, 0.1));
  ekf.correct(scalar(kRoll, 0.3, 0.1));
  ekf.correct(scalar(kVz, 1.0, 0.1));
  StateVector x = ekf.state();
  x(kVx) = 1.0;
  x(kPitch) = 0.5;
  x(kVpitch) = 0.2;
  ekf.setState(x, StateMatrix::Identity());
  ekf.predict(1.0);
  EXPECT_DOUBLE_EQ(ekf.state()(kZ), 0.0);
  EXPECT_DOUBLE_EQ(ekf.state()(kRoll), 0.0);
  EXPECT_DOUBLE_EQ(ekf.state()(kPitch), 0.0);
  EXPECT_DOUBLE_EQ(ekf.state()(kVpitch), 0.0);
  EXPECT_NEAR(ekf.state()(kX), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(ekf.covariance()(kZ, kX), 0.0);
  // A planar measurement still fuses normally.
  EXPECT_EQ(ekf.correct(scalar(kY, 1.0, 1.0)).outcome, UpdateOutcome::kFused);
}

TEST(Ekf, RejectsAndCountsBadMeasurements)
{
  Ekf ekf = initializedFilter();
  const StateVector before = ekf.state();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ekf.correct(scalar(kX, nan, 1.0)).check, MeasurementCheck::kNonFiniteValue);
  EXPECT_EQ(ekf.correct(scalar(kX, 1.0, std::numeric_limits<double>::infinity())).check,
            MeasurementCheck::kNonFiniteCovariance);
  EXPECT_EQ(ekf.correct(scalar(kX, 1.0, -2.0)).check, MeasurementCheck::kNotPositiveSemiDefinite);
  EXPECT_EQ(ekf.counters().rejected_invalid, 3u);
  EXPECT_EQ(ekf.counters().fused, 0u);
  EXPECT_TRUE(ekf.state() == before);
}

TEST(Ekf, ZeroVarianceMeasurementIsFlooredNotSingular)
{
  Ekf ekf = initializedFilter();
  EXPECT_EQ(ekf.correct(scalar(kX, 3.0, 0.0)).outcome, UpdateOutcome::kFused);
  EXPECT_NEAR(ekf.state()(kX), 3.0, 1e-6);
  EXPECT_TRUE(isSymmetricPositiveDefinite(ekf.covariance()));
}

TEST(Ekf, CovarianceStaysSymmetricPositiveDefiniteOverLongRun)
{
  EkfOptions options;
  options.initial_covariance = StateMatrix::Identity() * 1e-9;
  options.process_noise.covariance_per_s = StateMatrix::Identity() * 1e-4;
  Ekf ekf(options);
  ekf.correct(scalar(kVx, 1.0, 1e-9));
  for (int i = 0; i < 20000; ++i)
  {
    ekf.predict(0.01);
    ekf.correct(scalar(kVx, 1.0, 1e-9));
    ekf.correct(scalar(kYaw, 0.001 * i, 1e-9));
    ekf.correct(scalar(kVyaw, 0.1, 1e-9));
  }
  EXPECT_TRUE(isSymmetricPositiveDefinite(ekf.covariance()));
  EXPECT_TRUE(ekf.state().allFinite());
}

TEST(ProcessNoise, DynamicNoiseScalesPoseBlockWithSpeed)
{
  ProcessNoiseModel model;
  model.covariance_per_s = StateMatrix::Identity();
  model.dynamic_covariance_per_s = StateMatrix::Identity() * 2.0;
  model.use_dynamic = true;
  StateVector x = StateVector::Zero();
  EXPECT_DOUBLE_EQ(discreteProcessNoise(model, x, 0.5)(kX, kX), 0.0);
  EXPECT_DOUBLE_EQ(discreteProcessNoise(model, x, 0.5)(kVx, kVx), 0.5);
  x(kVx) = 3.0;
  x(kVyaw) = 4.0;  // |twist| = 5
  EXPECT_DOUBLE_EQ(discreteProcessNoise(model, x, 0.5)(kYaw, kYaw), 2.0 * 25.0 * 0.5);
  model.use_dynamic = false;
  EXPECT_DOUBLE_EQ(discreteProcessNoise(model, x, 0.5)(kYaw, kYaw), 0.5);
}
