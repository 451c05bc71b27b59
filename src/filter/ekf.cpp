#include "wheelchair_localization/filter/ekf.h"

#include <limits>

#include "wheelchair_localization/filter/angles.h"
#include "wheelchair_localization/filter/covariance_guard.h"
#include "wheelchair_localization/filter/motion_model.h"
#include "wheelchair_localization/filter/process_noise.h"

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

void wrapOrientation(StateVector& state)
{
  for (int i = kRoll; i <= kYaw; ++i)
  {
    state(i) = wrapAngle(state(i));
  }
}

}  // namespace

Ekf::Ekf(const EkfOptions& options) : options_(options), has_bias_states_(options.bias_states.any())
{
  reset();
}

void Ekf::reset()
{
  state_ = options_.initial_state;
  covariance_ = options_.initial_covariance;
  initialized_ = false;
  applyPlanarConstraint(state_, covariance_);
  bias_.setZero();
  augmented_covariance_.setZero();
  augmented_covariance_.topLeftCorner<kStateSize, kStateSize>() = covariance_;
  augmented_covariance_.bottomRightCorner<kBiasStateSize, kBiasStateSize>() =
      initialBiasCovariance(options_.bias_states);
}

void Ekf::extrapolate(double dt_s, StateVector& state, StateMatrix& covariance) const
{
  state = predictState(state_, dt_s);
  covariance = propagateCovariance(transitionBlocks(state_, dt_s), covariance_);
  covariance += discreteProcessNoise(options_.process_noise, state_, dt_s);
  applyPlanarConstraint(state, covariance);
}

void Ekf::setBiasProcess(const BiasStateOptions& process)
{
  for (int i = 0; i < kBiasStateSize; ++i)
  {
    BiasStateModel& model = options_.bias_states.models[i];
    if (model.enabled)
    {
      model.initial_std = process.models[i].initial_std;
      model.random_walk = process.models[i].random_walk;
      model.time_constant_s = process.models[i].time_constant_s;
    }
  }
}

void Ekf::predict(double dt_s)
{
  if (dt_s <= 0.0)
  {
    return;
  }
  if (has_bias_states_)
  {
    predictAugmented(dt_s);
    ++counters_.predictions;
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

void Ekf::predictAugmented(double dt_s)
{
  // Biases do not move the chair: F is block-diagonal, the pose-and-twist block the motion model's.
  const StateVector state = predictState(state_, dt_s);
  const StateMatrix pose_covariance = propagateCovariance(transitionBlocks(state_, dt_s), covariance_) +
                                      discreteProcessNoise(options_.process_noise, state_, dt_s);
  const StateMatrix transition = transitionJacobian(state_, dt_s);
  BiasVector bias_transition, bias_noise;
  biasTransition(options_.bias_states, dt_s, bias_transition, bias_noise);
  const Eigen::Matrix<double, kStateSize, kBiasStateSize> cross =
      transition.lazyProduct(augmented_covariance_.topRightCorner<kStateSize, kBiasStateSize>()) *
      bias_transition.asDiagonal();
  BiasMatrix bias_covariance = bias_transition.asDiagonal() *
                               augmented_covariance_.bottomRightCorner<kBiasStateSize, kBiasStateSize>() *
                               bias_transition.asDiagonal();
  bias_covariance.diagonal() += bias_noise;
  augmented_covariance_.topLeftCorner<kStateSize, kStateSize>() = pose_covariance;
  augmented_covariance_.topRightCorner<kStateSize, kBiasStateSize>() = cross;
  augmented_covariance_.bottomLeftCorner<kBiasStateSize, kStateSize>() = cross.transpose();
  augmented_covariance_.bottomRightCorner<kBiasStateSize, kBiasStateSize>() = bias_covariance;
  state_ = state;
  bias_ = bias_transition.cwiseProduct(bias_);
  applyPlanarConstraint(state_, augmented_covariance_);
  guardCovariance();
}

bool Ekf::passesInnovationChecks(const MeasurementVector& residual, const Eigen::LLT<MeasurementMatrix>& s_llt,
                                 double mahalanobis_threshold, UpdateResult& result)
{
  if (s_llt.info() != Eigen::Success)
  {
    result.outcome = UpdateOutcome::kRejectedNumerical;
    result.squared_mahalanobis = std::numeric_limits<double>::quiet_NaN();
    ++counters_.rejected_numerical;
    return false;
  }
  result.squared_mahalanobis = squaredMahalanobisDistance(residual, s_llt);
  result.rows = static_cast<int>(residual.size());
  if (!passesMahalanobisGate(result.squared_mahalanobis, mahalanobis_threshold))
  {
    result.outcome = UpdateOutcome::kRejectedByGate;
    ++counters_.rejected_by_gate;
    return false;
  }
  return true;
}

UpdateResult Ekf::correctAugmented(const Measurement& measurement, const MeasurementJacobian& jacobian)
{
  UpdateResult result;
  const int m = measurement.size();
  Eigen::Matrix<double, Eigen::Dynamic, kAugmentedStateSize, 0, kStateSize, kAugmentedStateSize> h(m,
                                                                                                   kAugmentedStateSize);
  h.leftCols<kStateSize>() = jacobian.state_jacobian;
  h.rightCols<kBiasStateSize>() = jacobian.bias_jacobian;
  MeasurementVector residual(m);
  for (int r = 0; r < m; ++r)
  {
    const double difference = measurement.values(r) - jacobian.predicted(r);
    residual(r) = isAngleIndex(measurement.state_indices[r]) ? wrapAngle(difference) : difference;
  }
  // C = P H^T and S = H P H^T + R from H's non-zero entries: a row measures a state element or two and
  // a bias, so this is a few columns of P where the general product would be 22 x m x 22.
  using AugmentedColumns =
      Eigen::Matrix<double, kAugmentedStateSize, Eigen::Dynamic, 0, kAugmentedStateSize, kStateSize>;
  AugmentedColumns cross = AugmentedColumns::Zero(kAugmentedStateSize, m);
  MeasurementMatrix innovation_covariance = measurement.covariance;
  for (int r = 0; r < m; ++r)
  {
    for (int j = 0; j < kAugmentedStateSize; ++j)
    {
      if (h(r, j) != 0.0)
      {
        cross.col(r) += h(r, j) * augmented_covariance_.col(j);
      }
    }
  }
  for (int r = 0; r < m; ++r)
  {
    for (int j = 0; j < kAugmentedStateSize; ++j)
    {
      if (h(r, j) != 0.0)
      {
        innovation_covariance.row(r) += h(r, j) * cross.row(j);
      }
    }
  }
  const Eigen::LLT<MeasurementMatrix> s_llt(innovation_covariance);
  if (!passesInnovationChecks(residual, s_llt, measurement.mahalanobis_threshold, result))
  {
    return result;
  }
  AugmentedColumns gain = s_llt.solve(cross.transpose()).transpose();
  for (int i = 0; i < kAugmentedStateSize; ++i)
  {
    if (jacobian.frozen[i])
    {
      gain.row(i).setZero();
    }
  }
  AugmentedVector state;
  state << state_, bias_;
  state.noalias() += gain.lazyProduct(residual);
  AugmentedMatrix covariance = augmented_covariance_;
  josephCovarianceUpdate<kAugmentedStateSize>(covariance, gain, innovation_covariance, cross);
  if (!state.allFinite() || !covariance.allFinite())
  {
    result.outcome = UpdateOutcome::kRejectedNumerical;
    ++counters_.rejected_numerical;
    return result;
  }
  state_ = state.head<kStateSize>();
  bias_ = state.tail<kBiasStateSize>();
  wrapOrientation(state_);
  augmented_covariance_ = covariance;
  applyPlanarConstraint(state_, augmented_covariance_);
  guardCovariance();
  ++counters_.fused;
  result.outcome = UpdateOutcome::kFused;
  return result;
}

UpdateResult Ekf::correct(const Measurement& measurement_in, const MeasurementJacobian* jacobian_in)
{
  UpdateResult result;
  result.check = checkMeasurement(measurement_in);
  if (result.check == MeasurementCheck::kValid && jacobian_in != nullptr &&
      (!has_bias_states_ || jacobian_in->size() != measurement_in.size() ||
       jacobian_in->state_jacobian.rows() != measurement_in.size() ||
       jacobian_in->bias_jacobian.rows() != measurement_in.size() || !jacobian_in->predicted.allFinite() ||
       !jacobian_in->state_jacobian.allFinite() || !jacobian_in->bias_jacobian.allFinite()))
  {
    result.check = MeasurementCheck::kJacobianMismatch;
  }
  if (result.check != MeasurementCheck::kValid)
  {
    result.outcome = UpdateOutcome::kRejectedInvalid;
    result.squared_mahalanobis = std::numeric_limits<double>::quiet_NaN();
    ++counters_.rejected_invalid;
    return result;
  }
  Measurement measurement = measurement_in;
  floorMeasurementVariance(measurement.covariance);
  MeasurementJacobian jacobian;
  if (has_bias_states_)
  {
    jacobian = jacobian_in != nullptr ? *jacobian_in : MeasurementJacobian::selection(state_, measurement);
  }
  if (!restrictToPlane(measurement, has_bias_states_ ? &jacobian : nullptr))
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
  if (has_bias_states_)
  {
    const MeasurementCheck check = result.check;
    result = correctAugmented(measurement, jacobian);
    result.check = check;
    return result;
  }

  const Innovation innovation = computeInnovation(state_, covariance_, measurement);
  const Eigen::LLT<MeasurementMatrix> s_llt(innovation.covariance);
  if (!passesInnovationChecks(innovation.residual, s_llt, measurement.mahalanobis_threshold, result))
  {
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
  wrapOrientation(state);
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
  wrapOrientation(state_);
  applyPlanarConstraint(state_, covariance_);
  augmented_covariance_.topLeftCorner<kStateSize, kStateSize>() = covariance_;
  augmented_covariance_.topRightCorner<kStateSize, kBiasStateSize>().setZero();
  augmented_covariance_.bottomLeftCorner<kBiasStateSize, kStateSize>().setZero();
  guardCovariance();
  initialized_ = true;
}

bool Ekf::restrictToPlane(Measurement& measurement, MeasurementJacobian* jacobian) const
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
  if (jacobian != nullptr)
  {
    MeasurementJacobian planar_jacobian;
    planar_jacobian.frozen = jacobian->frozen;  // the rows go, what the update may not move stays
    planar_jacobian.predicted.resize(kept);
    planar_jacobian.state_jacobian.resize(kept, kStateSize);
    planar_jacobian.bias_jacobian.resize(kept, kBiasStateSize);
    for (int r = 0; r < kept; ++r)
    {
      planar_jacobian.predicted(r) = jacobian->predicted(rows[r]);
      planar_jacobian.state_jacobian.row(r) = jacobian->state_jacobian.row(rows[r]);
      planar_jacobian.bias_jacobian.row(r) = jacobian->bias_jacobian.row(rows[r]);
    }
    *jacobian = planar_jacobian;
  }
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
    augmented_covariance_.block<1, kBiasStateSize>(i, kStateSize).setZero();
    augmented_covariance_.block<kBiasStateSize, 1>(kStateSize, i).setZero();
  }
  applyPlanarConstraint(state_, covariance_);
  augmented_covariance_.topLeftCorner<kStateSize, kStateSize>() = covariance_;
  guardCovariance();
  initialized_ = true;
}

template <typename Matrix>
void Ekf::applyPlanarConstraint(StateVector& state, Matrix& covariance) const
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
  if (has_bias_states_)
  {
    guardMatrix(augmented_covariance_);
    syncFromAugmented();
  }
  else
  {
    guardMatrix(covariance_);
  }
}

template <typename Matrix>
void Ekf::guardMatrix(Matrix& covariance)
{
  if (symmetrizeAndCheckDiagonal(covariance) && ++steps_since_full_check_ < kFullCheckInterval)
  {
    return;
  }
  steps_since_full_check_ = 0;
  if (enforceSymmetricPositiveDefinite(covariance, kMinCovarianceEigenvalue))
  {
    ++counters_.covariance_repairs;
  }
}

}  // namespace filter
}  // namespace wheelchair_localization
