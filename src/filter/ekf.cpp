#include "wheelchair_localization/filter/ekf.h"

#include <limits>

#include "wheelchair_localization/filter/angles.h"
#include "wheelchair_localization/filter/covariance_guard.h"
#include "wheelchair_localization/filter/motion_model.h"

namespace wheelchair_localization
{
namespace filter
{
namespace
{

// Variance given to pinned two_d_mode states and the floor for repaired
// covariances; tiny but keeps P invertible.
constexpr double kPinnedVariance = 1e-9;
constexpr double kMinCovarianceEigenvalue = 1e-12;
// Steps between full positive-definiteness checks (a 15x15 Cholesky each).
constexpr int kFullCheckInterval = 16;

}  // namespace

Ekf::Ekf(const EkfOptions& options) : options_(options)
{
  reset();
}

void Ekf::reset()
{
  state_ = options_.initial_state;
  covariance_ = options_.initial_covariance;
  initialized_ = false;
  applyPlanarConstraint(state_, covariance_);
}

void Ekf::extrapolate(double dt_s, StateVector& state, StateMatrix& covariance) const
{
  state = predictState(state_, dt_s);
  covariance = propagateCovariance(transitionBlocks(state_, dt_s), covariance_);
  covariance += discreteProcessNoise(options_.process_noise, state_, dt_s);
  applyPlanarConstraint(state, covariance);
}

void Ekf::predict(double dt_s)
{
  if (dt_s <= 0.0)
  {
    return;
  }
  StateVector state;
  StateMatrix covariance;
  extrapolate(dt_s, state, covariance);
  state_ = state;
  covariance_ = covariance;
  guardCovariance();
  ++counters_.predictions;
}

UpdateResult Ekf::correct(const Measurement& measurement_in)
{
  UpdateResult result;
  result.check = checkMeasurement(measurement_in);
  if (result.check != MeasurementCheck::kValid)
  {
    result.outcome = UpdateOutcome::kRejectedInvalid;
    result.squared_mahalanobis = std::numeric_limits<double>::quiet_NaN();
    ++counters_.rejected_invalid;
    return result;
  }
  Measurement measurement = measurement_in;
  floorMeasurementVariance(measurement.covariance);
  if (!restrictToPlane(measurement))
  {
    // Everything it measured is pinned: nothing to learn, nothing wrong.
    result.outcome = UpdateOutcome::kFused;
    return result;
  }
  if (!initialized_)
  {
    initializeFrom(measurement);
    result.outcome = UpdateOutcome::kInitialized;
    return result;
  }

  const Innovation innovation = computeInnovation(state_, covariance_, measurement);
  const Eigen::LLT<MeasurementMatrix> s_llt(innovation.covariance);
  if (s_llt.info() != Eigen::Success)
  {
    result.outcome = UpdateOutcome::kRejectedNumerical;
    result.squared_mahalanobis = std::numeric_limits<double>::quiet_NaN();
    ++counters_.rejected_numerical;
    return result;
  }
  result.squared_mahalanobis = squaredMahalanobisDistance(innovation.residual, s_llt);
  if (!passesMahalanobisGate(result.squared_mahalanobis, measurement.mahalanobis_threshold))
  {
    result.outcome = UpdateOutcome::kRejectedByGate;
    ++counters_.rejected_by_gate;
    return result;
  }

  const GainMatrix gain = kalmanGain(innovation, s_llt);
  StateVector state = state_;
  state.noalias() += gain * innovation.residual;
  StateMatrix covariance = covariance_;
  josephCovarianceUpdate(covariance, gain, innovation);
  if (!state.allFinite() || !covariance.allFinite())
  {
    result.outcome = UpdateOutcome::kRejectedNumerical;
    ++counters_.rejected_numerical;
    return result;
  }
  for (int i = kRoll; i <= kYaw; ++i)
  {
    state(i) = wrapAngle(state(i));
  }
  applyPlanarConstraint(state, covariance);
  state_ = state;
  covariance_ = covariance;
  guardCovariance();
  ++counters_.fused;
  result.outcome = UpdateOutcome::kFused;
  return result;
}

void Ekf::setState(const StateVector& state, const StateMatrix& covariance)
{
  state_ = state;
  covariance_ = covariance;
  for (int i = kRoll; i <= kYaw; ++i)
  {
    state_(i) = wrapAngle(state_(i));
  }
  applyPlanarConstraint(state_, covariance_);
  guardCovariance();
  initialized_ = true;
}

bool Ekf::restrictToPlane(Measurement& measurement) const
{
  if (!options_.two_d_mode)
  {
    return true;
  }
  int kept = 0;
  const int m = measurement.size();
  std::array<int, kStateSize> rows{};
  for (int r = 0; r < m; ++r)
  {
    if (!isOutOfPlaneIndex(measurement.state_indices[r]))
    {
      rows[kept++] = r;
    }
  }
  if (kept == m)
  {
    return true;
  }
  Measurement planar = measurement;
  planar.values.resize(kept);
  planar.covariance.resize(kept, kept);
  for (int r = 0; r < kept; ++r)
  {
    planar.state_indices[r] = measurement.state_indices[rows[r]];
    planar.values(r) = measurement.values(rows[r]);
    for (int c = 0; c < kept; ++c)
    {
      planar.covariance(r, c) = measurement.covariance(rows[r], rows[c]);
    }
  }
  measurement = planar;
  return kept > 0;
}

void Ekf::initializeFrom(const Measurement& measurement)
{
  const int m = measurement.size();
  for (int r = 0; r < m; ++r)
  {
    const int i = measurement.state_indices[r];
    state_(i) = isAngleIndex(i) ? wrapAngle(measurement.values(r)) : measurement.values(r);
    for (int c = 0; c < m; ++c)
    {
      covariance_(i, measurement.state_indices[c]) = measurement.covariance(r, c);
    }
  }
  applyPlanarConstraint(state_, covariance_);
  guardCovariance();
  initialized_ = true;
}

void Ekf::applyPlanarConstraint(StateVector& state, StateMatrix& covariance) const
{
  if (!options_.two_d_mode)
  {
    return;
  }
  for (int i = 0; i < kStateSize; ++i)
  {
    if (isOutOfPlaneIndex(i))
    {
      state(i) = 0.0;
      covariance.row(i).setZero();
      covariance.col(i).setZero();
      covariance(i, i) = kPinnedVariance;
    }
  }
}

void Ekf::guardCovariance()
{
  if (symmetrizeAndCheckDiagonal(covariance_) && ++steps_since_full_check_ < kFullCheckInterval)
  {
    return;
  }
  steps_since_full_check_ = 0;
  if (enforceSymmetricPositiveDefinite(covariance_, kMinCovarianceEigenvalue))
  {
    ++counters_.covariance_repairs;
  }
}

}  // namespace filter
}  // namespace wheelchair_localization
