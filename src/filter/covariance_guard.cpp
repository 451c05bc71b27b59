#include "wheelchair_localization/filter/covariance_guard.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace wheelchair_localization
{
namespace filter
{

namespace
{

template <typename Matrix>
bool symmetrize(Matrix& covariance)
{
  const Matrix symmetric = 0.5 * (covariance + covariance.transpose());
  covariance = symmetric;
  return (covariance.diagonal().array() > 0.0).all();
}

template <typename Matrix>
bool enforcePositiveDefinite(Matrix& covariance, double min_eigenvalue)
{
  const Matrix symmetric = 0.5 * (covariance + covariance.transpose());
  covariance = symmetric;
  if ((covariance.diagonal().array() > 0.0).all())
  {
    const Eigen::LLT<Matrix> llt(covariance);
    if (llt.info() == Eigen::Success)
    {
      return false;
    }
  }
  Eigen::SelfAdjointEigenSolver<Matrix> eigen(covariance);
  const Eigen::Matrix<double, Matrix::RowsAtCompileTime, 1> clamped = eigen.eigenvalues().cwiseMax(min_eigenvalue);
  covariance = eigen.eigenvectors() * clamped.asDiagonal() * eigen.eigenvectors().transpose();
  covariance = 0.5 * (covariance + covariance.transpose());
  return true;
}

}  // namespace

bool symmetrizeAndCheckDiagonal(StateMatrix& covariance)
{
  return symmetrize(covariance);
}

bool symmetrizeAndCheckDiagonal(AugmentedMatrix& covariance)
{
  return symmetrize(covariance);
}

bool enforceSymmetricPositiveDefinite(StateMatrix& covariance, double min_eigenvalue)
{
  return enforcePositiveDefinite(covariance, min_eigenvalue);
}

bool enforceSymmetricPositiveDefinite(AugmentedMatrix& covariance, double min_eigenvalue)
{
  return enforcePositiveDefinite(covariance, min_eigenvalue);
}

}  // namespace filter
}  // namespace wheelchair_localization
