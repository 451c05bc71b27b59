// The pieces of the EKF correction step, one equation each:
//   y = z - H x        (angles wrapped)
//   S = H P H^T + R
//   d^2 = y^T S^-1 y   (gate: reject when d^2 >= threshold^2)
//   K = P H^T S^-1
//   x = x + K y
//   P = (I - K H) P (I - K H)^T + K R K^T   (Joseph form)
// H only selects state elements, so H P H^T and P H^T are block reads of P.
#ifndef WHEELCHAIR_LOCALIZATION_FILTER_MEASUREMENT_UPDATE_H
#define WHEELCHAIR_LOCALIZATION_FILTER_MEASUREMENT_UPDATE_H

#include <Eigen/Cholesky>

#include "wheelchair_localization/filter/measurement.h"

namespace wheelchair_localization
{
namespace filter
{

enum class MeasurementCheck
{
  kValid,
  kEmpty,
  kBadStateIndex,
  kNonFiniteValue,
  kNonFiniteCovariance,
  kAsymmetricCovariance,
  kNotPositiveSemiDefinite,
  kJacobianMismatch,  // a jacobian of other rows, or given to a filter without bias states
};

const char* toString(MeasurementCheck check);

// Smallest variance a measurement may claim; zero covariances (common from
// drivers that leave them unset) are raised to this so S stays invertible.
constexpr double kMinMeasurementVariance = 1e-9;

// Validates values and covariance without modifying them.
MeasurementCheck checkMeasurement(const Measurement& measurement);

// Raises diagonal entries below kMinMeasurementVariance.
void floorMeasurementVariance(MeasurementMatrix& covariance);

using GainMatrix = Eigen::Matrix<double, kStateSize, Eigen::Dynamic, 0, kStateSize, kStateSize>;

struct Innovation
{
  MeasurementVector residual;         // y
  MeasurementMatrix covariance;       // S
  GainMatrix state_cross_covariance;  // P H^T
};

Innovation computeInnovation(const StateVector& state, const StateMatrix& covariance, const Measurement& measurement);

// Squared Mahalanobis distance y^T S^-1 y, from a factorisation of S.
double squaredMahalanobisDistance(const MeasurementVector& residual,
                                  const Eigen::LLT<MeasurementMatrix>& innovation_covariance_llt);

bool passesMahalanobisGate(double squared_distance, double threshold);

// K = P H^T S^-1.
GainMatrix kalmanGain(const Innovation& innovation, const Eigen::LLT<MeasurementMatrix>& innovation_covariance_llt);

// P = (I - K H) P (I - K H)^T + K R K^T, in O(n^2 m) from the innovation's P H^T and S
// (computed from the same P).
void josephCovarianceUpdate(StateMatrix& covariance, const GainMatrix& gain, const Innovation& innovation);

// The same for a state of any size n (the 15-element one's above, the bias-augmented filter's): P is n x n,
// the gain K and the cross-covariance C = P H^T are n x m, S is m x m.
// (I - K H) P (I - K H)^T + K R K^T = P - K C^T - C K^T + K S K^T, exact for any K, which is the Joseph
// form's point; written as P + [K S - C, -K] [K, C]^T it is 2m fixed-size rank-one updates, for these
// sizes (m up to 15) faster than general products, whose packing costs more than their arithmetic.
template <int N>
void josephCovarianceUpdate(Eigen::Matrix<double, N, N>& covariance,
                            const Eigen::Matrix<double, N, Eigen::Dynamic, 0, N, kStateSize>& gain,
                            const MeasurementMatrix& innovation_covariance,
                            const Eigen::Matrix<double, N, Eigen::Dynamic, 0, N, kStateSize>& cross)
{
  const int m = static_cast<int>(gain.cols());
  Eigen::Matrix<double, N, Eigen::Dynamic, 0, N, 2 * kStateSize> left(N, 2 * m);
  Eigen::Matrix<double, N, Eigen::Dynamic, 0, N, 2 * kStateSize> right(N, 2 * m);
  left.leftCols(m).noalias() = gain.lazyProduct(innovation_covariance);
  left.leftCols(m) -= cross;
  left.rightCols(m) = -gain;
  right.leftCols(m) = gain;
  right.rightCols(m) = cross;
  for (int k = 0; k < 2 * m; ++k)
  {
    covariance.noalias() += left.col(k) * right.col(k).transpose();
  }
}

}  // namespace filter
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_FILTER_MEASUREMENT_UPDATE_H
