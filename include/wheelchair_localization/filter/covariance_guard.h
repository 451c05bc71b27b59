#ifndef WHEELCHAIR_LOCALIZATION_FILTER_COVARIANCE_GUARD_H
#define WHEELCHAIR_LOCALIZATION_FILTER_COVARIANCE_GUARD_H

#include "wheelchair_localization/filter/bias_states.h"
#include "wheelchair_localization/filter/state_layout.h"

namespace wheelchair_localization
{
namespace filter
{

// Rounding in P = F P F^T + Q and in the update slowly breaks symmetry and,
// with tiny variances such as an initial covariance of 1e-9, definiteness.
// Symmetrises P, and when a Cholesky factorisation fails, rebuilds P from its
// eigen-decomposition with eigenvalues raised to `min_eigenvalue`.
// Returns true when a repair (beyond symmetrising) was needed. `covariance`
// must be finite: non-finite results are the caller's to reject.
bool enforceSymmetricPositiveDefinite(StateMatrix& covariance, double min_eigenvalue);
bool enforceSymmetricPositiveDefinite(AugmentedMatrix& covariance, double min_eigenvalue);

// The cheap part alone: symmetrises P and reports whether its diagonal is
// positive. Predictions (F P F^T + Q) and Joseph updates keep P positive
// definite up to rounding, so the filter runs this every step and the full
// factorisation check only every few steps or when this fails.
bool symmetrizeAndCheckDiagonal(StateMatrix& covariance);
bool symmetrizeAndCheckDiagonal(AugmentedMatrix& covariance);

}  // namespace filter
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_FILTER_COVARIANCE_GUARD_H
