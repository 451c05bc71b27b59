#include <gtest/gtest.h>

#include <limits>

#include <Eigen/LU>

#include "wheelchair_localization/filter/measurement_update.h"
#include "scalar_measurement.h"

using namespace wheelchair_localization::filter;

namespace
{

Measurement scalar(int index, double value, double variance)
{
  return scalarMeasurement(index, value, variance);
}

Measurement pair(double c01)
{
  Measurement m;
  m.state_indices[0] = kX;
  m.state_indices[1] = kY;
  m.values = MeasurementVector::Zero(2);
  m.covariance.resize(2, 2);
  m.covariance << 1.0, c01, c01, 1.0;
  return m;
}

}  // namespace

TEST(CheckMeasurement, AcceptsValid)
{
  EXPECT_EQ(checkMeasurement(scalar(kX, 1.0, 0.5)), MeasurementCheck::kValid);
  EXPECT_EQ(checkMeasurement(pair(0.5)), MeasurementCheck::kValid);
  EXPECT_EQ(checkMeasurement(scalar(kX, 1.0, 0.0)), MeasurementCheck::kValid);
}

TEST(CheckMeasurement, RejectsEachDefect)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(checkMeasurement(Measurement()), MeasurementCheck::kEmpty);
  EXPECT_EQ(checkMeasurement(scalar(kX, nan, 1.0)), MeasurementCheck::kNonFiniteValue);
  EXPECT_EQ(checkMeasurement(scalar(kX, inf, 1.0)), MeasurementCheck::kNonFiniteValue);
  EXPECT_EQ(checkMeasurement(scalar(kX, 0.0, nan)), MeasurementCheck::kNonFiniteCovariance);
  EXPECT_EQ(checkMeasurement(scalar(kX, 0.0, -1.0)), MeasurementCheck::kNotPositiveSemiDefinite);
  EXPECT_EQ(checkMeasurement(scalar(99, 0.0, 1.0)), MeasurementCheck::kBadStateIndex);
  EXPECT_EQ(checkMeasurement(pair(2.0)), MeasurementCheck::kNotPositiveSemiDefinite);
  Measurement asymmetric = pair(0.5);
  asymmetric.covariance(0, 1) = 0.4;
  EXPECT_EQ(checkMeasurement(asymmetric), MeasurementCheck::kAsymmetricCovariance);
}

TEST(MeasurementUpdate, ScalarGainAndJosephMatchTextbook)
{
  StateMatrix p = StateMatrix::Identity();
  p(kX, kX) = 4.0;
  const StateVector x = StateVector::Zero();
  const Measurement m = scalar(kX, 10.0, 1.0);
  const Innovation innovation = computeInnovation(x, p, m);
  EXPECT_DOUBLE_EQ(innovation.residual(0), 10.0);
  EXPECT_DOUBLE_EQ(innovation.covariance(0, 0), 5.0);
  const Eigen::LLT<MeasurementMatrix> llt(innovation.covariance);
  EXPECT_DOUBLE_EQ(squaredMahalanobisDistance(innovation.residual, llt), 20.0);
  const GainMatrix k = kalmanGain(innovation, llt);
  EXPECT_DOUBLE_EQ(k(kX, 0), 0.8);
  EXPECT_DOUBLE_EQ(k(kY, 0), 0.0);
  josephCovarianceUpdate(p, k, innovation);
  EXPECT_NEAR(p(kX, kX), 0.8, 1e-12);
  EXPECT_NEAR(p(kY, kY), 1.0, 1e-12);
}

TEST(MeasurementUpdate, JosephEqualsDenseFormWithCorrelations)
{
  StateMatrix a = StateMatrix::Random();
  StateMatrix p = a * a.transpose() + StateMatrix::Identity();
  Measurement m = pair(0.3);
  m.state_indices[0] = kYaw;
  m.state_indices[1] = kVx;
  const Innovation innovation = computeInnovation(StateVector::Zero(), p, m);
  const Eigen::LLT<MeasurementMatrix> llt(innovation.covariance);
  const GainMatrix k = kalmanGain(innovation, llt);

  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(2, kStateSize);
  h(0, kYaw) = 1.0;
  h(1, kVx) = 1.0;
  const Eigen::MatrixXd s = h * p * h.transpose() + Eigen::MatrixXd(m.covariance);
  const Eigen::MatrixXd k_dense = p * h.transpose() * s.inverse();
  EXPECT_LT((Eigen::MatrixXd(k) - k_dense).cwiseAbs().maxCoeff(), 1e-10);
  const Eigen::MatrixXd i_kh = Eigen::MatrixXd::Identity(kStateSize, kStateSize) - k_dense * h;
  const Eigen::MatrixXd expected =
      i_kh * p * i_kh.transpose() + k_dense * Eigen::MatrixXd(m.covariance) * k_dense.transpose();
  StateMatrix p_optimal = p;
  josephCovarianceUpdate(p_optimal, k, innovation);
  EXPECT_LT((Eigen::MatrixXd(p_optimal) - expected).cwiseAbs().maxCoeff(), 1e-10);

  // The Joseph form holds for any gain, not only the optimal one (that is what it is for).
  const GainMatrix k_off = k * 0.7;
  const Eigen::MatrixXd i_kh_off = Eigen::MatrixXd::Identity(kStateSize, kStateSize) - Eigen::MatrixXd(k_off) * h;
  const Eigen::MatrixXd expected_off = i_kh_off * p * i_kh_off.transpose() + Eigen::MatrixXd(k_off) *
                                                                                 Eigen::MatrixXd(m.covariance) *
                                                                                 Eigen::MatrixXd(k_off).transpose();
  josephCovarianceUpdate(p, k_off, innovation);
  EXPECT_LT((Eigen::MatrixXd(p) - expected_off).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(MeasurementUpdate, AngleResidualTakesShortWay)
{
  StateVector x = StateVector::Zero();
  x(kYaw) = 3.1;
  const Innovation innovation = computeInnovation(x, StateMatrix::Identity(), scalar(kYaw, -3.1, 1.0));
  EXPECT_NEAR(innovation.residual(0), 2.0 * M_PI - 6.2, 1e-12);
}

TEST(MeasurementUpdate, GateUsesSquaredThreshold)
{
  EXPECT_TRUE(passesMahalanobisGate(3.99, 2.0));
  EXPECT_FALSE(passesMahalanobisGate(4.0, 2.0));
  EXPECT_TRUE(passesMahalanobisGate(1e300, std::numeric_limits<double>::max()));
}

TEST(MeasurementUpdate, SelectMeasurementKeepsChosenRowsAndCovariance)
{
  StateVector values = StateVector::LinSpaced(0.0, 14.0);
  StateMatrix covariance = StateMatrix::Identity();
  covariance(kVx, kVyaw) = covariance(kVyaw, kVx) = 0.25;
  UpdateVector mask{};
  mask[kVx] = mask[kVyaw] = true;
  const Measurement m = selectMeasurement(1.5, 3, 0, values, covariance, mask, 5.0);
  ASSERT_EQ(m.size(), 2);
  EXPECT_EQ(m.state_indices[0], kVx);
  EXPECT_EQ(m.state_indices[1], kVyaw);
  EXPECT_DOUBLE_EQ(m.values(1), 11.0);
  EXPECT_DOUBLE_EQ(m.covariance(0, 1), 0.25);
  EXPECT_EQ(m.sensor_id, 3);
  EXPECT_DOUBLE_EQ(m.mahalanobis_threshold, 5.0);
}
