// Extended Kalman filter over robot_localization's 15-element state, optionally augmented by sensor
// bias states (bias_states.h) with their full cross-covariance.
// ROS-free: times are plain seconds, measurements are already in state frames.
#ifndef WHEELCHAIR_LOCALIZATION_FILTER_EKF_H
#define WHEELCHAIR_LOCALIZATION_FILTER_EKF_H

#include <cstdint>

#include "wheelchair_localization/filter/bias_states.h"
#include "wheelchair_localization/filter/measurement.h"
#include "wheelchair_localization/filter/measurement_jacobian.h"
#include "wheelchair_localization/filter/measurement_update.h"
#include "wheelchair_localization/filter/process_noise.h"
#include "wheelchair_localization/filter/state_layout.h"

namespace wheelchair_localization
{
namespace filter
{

struct EkfOptions
{
  ProcessNoiseModel process_noise;
  StateVector initial_state = StateVector::Zero();
  StateMatrix initial_covariance = StateMatrix::Identity() * 1e-9;
  // Pins z, roll, pitch and their rates (and az) to zero for planar robots.
  bool two_d_mode = false;
  // None enabled (the default): robot_localization's 15 elements alone, on the selection-only path.
  BiasStateOptions bias_states;
};

enum class UpdateOutcome
{
  kFused,
  kInitialized,  // first measurement: copied into the state (robot_localization's start-up)
  kRejectedInvalid,
  kRejectedByGate,
  kRejectedNumerical,
};

struct UpdateResult
{
  UpdateOutcome outcome = UpdateOutcome::kFused;
  MeasurementCheck check = MeasurementCheck::kValid;
  // Normalised innovation squared, y^T S^-1 y (NIS); NaN when not computed.
  double squared_mahalanobis = 0.0;
  int rows = 0;  // the rows it was computed over (its chi-square degrees of freedom)
};

struct EkfCounters
{
  std::uint64_t predictions = 0;
  std::uint64_t fused = 0;
  std::uint64_t rejected_invalid = 0;
  std::uint64_t rejected_by_gate = 0;
  std::uint64_t rejected_numerical = 0;
  std::uint64_t covariance_repairs = 0;
};

class Ekf
{
public:
  explicit Ekf(const EkfOptions& options);

  // Back to the initial state and covariance, waiting for a first measurement.
  void reset();

  // x = f(x), P = F P F^T + Q(dt).
  void predict(double dt_s);

  // Fuses a measurement, or, before the first one, initialises the measured
  // state elements (and their covariance block) from it. A jacobian (rows matching the measurement's)
  // replaces the selection; only a filter with bias states takes one.
  UpdateResult correct(const Measurement& measurement, const MeasurementJacobian* jacobian = nullptr);

  // Replaces state and covariance (set_pose); marks the filter initialised. Bias states keep their
  // estimate and variance (the sensors did not change), uncorrelated with the new pose.
  void setState(const StateVector& state, const StateMatrix& covariance);

  const StateVector& state() const { return state_; }
  const StateMatrix& covariance() const { return covariance_; }
  bool isInitialized() const { return initialized_; }
  const EkfCounters& counters() const { return counters_; }
  bool hasBiasStates() const { return has_bias_states_; }
  // Zero and the prior's covariance without bias states.
  const BiasVector& biasState() const { return bias_; }
  Eigen::Block<const AugmentedMatrix, kBiasStateSize, kBiasStateSize> biasCovariance() const
  {
    return augmented_covariance_.bottomRightCorner<kBiasStateSize, kBiasStateSize>();
  }
  // [pose-and-twist, bias] as one covariance (its top-left block is covariance()).
  const AugmentedMatrix& augmentedCovariance() const { return augmented_covariance_; }

  // The bias states' processes (random walk or Gauss-Markov, bias_states.h) from the next prediction on:
  // for a model that learns from the data how fast a bias wanders. Which biases are states stays.
  const BiasStateOptions& biasProcess() const { return options_.bias_states; }
  void setBiasProcess(const BiasStateOptions& process);

  // The state and covariance dt_s ahead, without changing the filter.
  void extrapolate(double dt_s, StateVector& state, StateMatrix& covariance) const;

private:
  // Drops out-of-plane rows (and the jacobian's) in two_d_mode (returns false if nothing is left).
  bool restrictToPlane(Measurement& measurement, MeasurementJacobian* jacobian) const;
  void initializeFrom(const Measurement& measurement);
  template <typename Matrix>
  void applyPlanarConstraint(StateVector& state, Matrix& covariance) const;
  void guardCovariance();
  template <typename Matrix>
  void guardMatrix(Matrix& covariance);
  void predictAugmented(double dt_s);
  UpdateResult correctAugmented(const Measurement& measurement, const MeasurementJacobian& jacobian);
  // False (result filled in and counted) when S cannot be factorised or the gate rejects the innovation.
  bool passesInnovationChecks(const MeasurementVector& residual, const Eigen::LLT<MeasurementMatrix>& s_llt,
                              double mahalanobis_threshold, UpdateResult& result);
  // covariance_ from the augmented covariance's pose-and-twist block.
  void syncFromAugmented() { covariance_ = augmented_covariance_.topLeftCorner<kStateSize, kStateSize>(); }

  EkfOptions options_;
  StateVector state_;
  StateMatrix covariance_;
  bool has_bias_states_;
  BiasVector bias_;
  // With bias states the whole covariance lives here (covariance_ a copy of its first block); without,
  // it holds the prior and is never changed.
  AugmentedMatrix augmented_covariance_;
  bool initialized_ = false;
  int steps_since_full_check_ = 0;
  EkfCounters counters_;
};

}  // namespace filter
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_FILTER_EKF_H
