#include "wheelchair_localization/filter/measurement_update.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

#include "wheelchair_localization/filter/angles.h"

namespace wheelchair_localization
{
namespace filter
{

const char* toString(MeasurementCheck check)
{
  switch (check)
  {
    case MeasurementCheck::kValid:
      return "valid";
    case MeasurementCheck::kEmpty:
      return "empty";
    case MeasurementCheck::kBadStateIndex:
      return "bad state index";
    case MeasurementCheck::kNonFiniteValue:
      return "NaN or Inf value";
    case MeasurementCheck::kNonFiniteCovariance:
      return "NaN or Inf covariance";
    case MeasurementCheck::kAsymmetricCovariance:
      return "covariance not symmetric";
    case MeasurementCheck::kNotPositiveSemiDefinite:
      return "covariance not positive semi-definite";
    case MeasurementCheck::kJacobianMismatch:
      return "jacobian does not match the measurement or the filter";
  }
  return "unknown";
}

MeasurementCheck checkMeasurement(const Measurement& measurement)
{
  const int m = measurement.size();
  if (m == 0)
  {
    return MeasurementCheck::kEmpty;
  }
  if (measurement.covariance.rows() != m || measurement.covariance.cols() != m)
  {
    return MeasurementCheck::kBadStateIndex;
  }
  for (int r = 0; r < m; ++r)
  {
    if (measurement.state_indices[r] < 0 || measurement.state_indices[r] >= kStateSize)
    {
      return MeasurementCheck::kBadStateIndex;
    }
  }
  if (!measurement.values.allFinite())
  {
    return MeasurementCheck::kNonFiniteValue;
  }
  const MeasurementMatrix& r = measurement.covariance;
  if (!r.allFinite())
  {
    return MeasurementCheck::kNonFiniteCovariance;
  }
  const double scale = std::max(1.0, r.cwiseAbs().maxCoeff());
  if ((r - r.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
  {
    return MeasurementCheck::kAsymmetricCovariance;
  }
  // Negative diagonal is the common defect and is cheap to find; the
  // eigenvalues catch the rest (a negative-definite off-diagonal structure).
  if ((r.diagonal().array() < 0.0).any())
  {
    return MeasurementCheck::kNotPositiveSemiDefinite;
  }
  if (!r.isDiagonal())
  {
    const Eigen::SelfAdjointEigenSolver<MeasurementMatrix> eigen(r, Eigen::EigenvaluesOnly);
    if (eigen.info() != Eigen::Success || eigen.eigenvalues().minCoeff() < -1e-9 * scale)
    {
      return MeasurementCheck::kNotPositiveSemiDefinite;
    }
  }
  return MeasurementCheck::kValid;
}

void floorMeasurementVariance(MeasurementMatrix& covariance)
{
  for (int i = 0; i < covariance.rows(); ++i)
  {
    covariance(i, i) = std::max(covariance(i, i), kMinMeasurementVariance);
  }
}

Innovation computeInnovation(const StateVector& state, const StateMatrix& covariance, const Measurement& measurement)
{
  const int m = measurement.size();
  const auto& idx = measurement.state_indices;
  Innovation innovation;
  innovation.residual.resize(m);
  innovation.covariance.resize(m, m);
  innovation.state_cross_covariance.resize(kStateSize, m);
  for (int r = 0; r < m; ++r)
  {
    const double difference = measurement.values(r) - state(idx[r]);
    innovation.residual(r) = isAngleIndex(idx[r]) ? wrapAngle(difference) : difference;
    innovation.state_cross_covariance.col(r) = covariance.col(idx[r]);
    for (int c = 0; c < m; ++c)
    {
      innovation.covariance(r, c) = covariance(idx[r], idx[c]) + measurement.covariance(r, c);
    }
  }
  return innovation;
}

double squaredMahalanobisDistance(const MeasurementVector& residual,
                                  const Eigen::LLT<MeasurementMatrix>& innovation_covariance_llt)
{
  return residual.dot(innovation_covariance_llt.solve(residual));
}

bool passesMahalanobisGate(double squared_distance, double threshold)
{
  // threshold^2 overflows to +inf for the "accept all" default, which is what we want.
  return squared_distance < threshold * threshold;
}

GainMatrix kalmanGain(const Innovation& innovation, const Eigen::LLT<MeasurementMatrix>& innovation_covariance_llt)
{
  // K = P H^T S^-1  <=>  K^T = S^-1 (P H^T)^T, S symmetric.
  return innovation_covariance_llt.solve(innovation.state_cross_covariance.transpose()).transpose();
}

void josephCovarianceUpdate(StateMatrix& covariance, const GainMatrix& gain, const Innovation& innovation)
{
  josephCovarianceUpdate<kStateSize>(covariance, gain, innovation.covariance, innovation.state_cross_covariance);
}

}  // namespace filter
}  // namespace wheelchair_localization
