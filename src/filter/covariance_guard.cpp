#include "wheelchair_localization/filter/covariance_guard.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace wheelchair_localization
{
namespace filter
{

bool symmetrizeAndCheckDiagonal(StateMatrix& covariance)
{
  const StateMatrix symmetric = 0.5 * (covariance + covariance.transpose());
  covariance = symmetric;
  return (covariance.diagonal().array() > 0.0).all();
}

bool enforceSymmetricPositiveDefinite(StateMatrix& covariance, double min_eigenvalue)
{
  const StateMatrix symmetric = 0.5 * (covariance + covariance.transpose());
  covariance = symmetric;
  if ((covariance.diagonal().array() > 0.0).all())
  {
    const Eigen::LLT<StateMatrix> llt(covariance);
    if (llt.info() == Eigen::Success)
    {
      return false;
    }
  }
  Eigen::SelfAdjointEigenSolver<StateMatrix> eigen(covariance);
  const StateVector clamped = eigen.eigenvalues().cwiseMax(min_eigenvalue);
  covariance = eigen.eigenvectors() * clamped.asDiagonal() * eigen.eigenvectors().transpose();
  covariance = 0.5 * (covariance + covariance.transpose());
  return true;
}

}  // namespace filter
}  // namespace wheelchair_localization
