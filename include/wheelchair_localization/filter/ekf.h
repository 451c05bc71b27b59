// Extended Kalman filter over robot_localization's 15-element state.
// ROS-free: times are plain seconds, measurements are already in state frames.
#ifndef WHEELCHAIR_LOCALIZATION_FILTER_EKF_H
#define WHEELCHAIR_LOCALIZATION_FILTER_EKF_H

#include <cstdint>

#include "wheelchair_localization/filter/measurement.h"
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
  // state elements (and their covariance block) from it.
  UpdateResult correct(const Measurement& measurement);

  // Replaces state and covariance (set_pose); marks the filter initialised.
  void setState(const StateVector& state, const StateMatrix& covariance);

  const StateVector& state() const { return state_; }
  const StateMatrix& covariance() const { return covariance_; }
  bool isInitialized() const { return initialized_; }
  const EkfCounters& counters() const { return counters_; }

  // The state and covariance dt_s ahead, without changing the filter.
  void extrapolate(double dt_s, StateVector& state, StateMatrix& covariance) const;

private:
  // Drops out-of-plane rows in two_d_mode (returns false if nothing is left).
  bool restrictToPlane(Measurement& measurement) const;
  void initializeFrom(const Measurement& measurement);
  void applyPlanarConstraint(StateVector& state, StateMatrix& covariance) const;
  void guardCovariance();

  EkfOptions options_;
  StateVector state_;
  StateMatrix covariance_;
  bool initialized_ = false;
  int steps_since_full_check_ = 0;
  EkfCounters counters_;
};

}  // namespace filter
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_FILTER_EKF_H
