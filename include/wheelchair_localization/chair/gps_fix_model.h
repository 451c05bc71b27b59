// A consumer receiver's fixes as the filter should see them: their error is mostly a slowly wandering
// offset (minutes) plus a little white noise, so a fix measures position plus a first-order
// Gauss-Markov bias (a state of the filter, x and y) with the white rest of its reported variance;
// how fast the error wanders is learnt from the fixes against the dead reckoning
// (GpsErrorProcessEstimator) and only ever makes the filter trust the GPS less; a fix that steps off
// the dead reckoning (a multipath jump, MultipathStepDetector) or lies beyond the innovation gate is not
// fused; a fix that arrives after the filter has moved on is moved along by the filter's velocity.
// ROS-free.
#ifndef WHEELCHAIR_LOCALIZATION_CHAIR_GPS_FIX_MODEL_H
#define WHEELCHAIR_LOCALIZATION_CHAIR_GPS_FIX_MODEL_H

#include <cstdint>

#include "wheelchair_localization/chair/gps_error_process_estimator.h"
#include "wheelchair_localization/filter/bias_states.h"
#include "wheelchair_localization/filter/ekf.h"

namespace wheelchair_localization
{
namespace chair
{

struct GpsFixOptions
{
  bool gps_bias_estimation = false;
  // BU-353 datasheet: 2.5 m CEP = 2.1 m per axis, nearly all of it correlated over minutes (ionosphere,
  // satellite geometry); 2 sigma^2 / tau = 0.027 m^2/s, the wander rate of the real BU-353 capture in
  // ../shared/data/nmea (0.026 m^2/s over lags of 1-10 s). Its still fixes jitter by 0.1 m; 0.5 m allows
  // for a moving antenna and a street's multipath.
  double gps_bias_time_constant_s = 300.0;
  double gps_bias_std_m = 2.0;
  double gps_white_noise_std_m = 0.5;  // fix-to-fix jitter (the learnt wander rate's prior)
  double gps_innovation_gate_sigma = 4.0;
  // Where the map's origin is the first fix (navsat_transform without a `datum`), every fix is seen
  // relative to that fix, whose own error e0 stays in all of them: a fix's error is then e(t) - e0,
  // which starts at nil and whose variance grows to twice the receiver's, 2 sigma^2 (1 - exp(-t/tau)).
  // A Gauss-Markov state of sigma sqrt(2) and time constant 2 tau started at nil has exactly that
  // variance at every t, and the receiver's wander rate 2 sigma^2 / tau over short lags: the state's
  // process is that one. false: the map's datum is surveyed, the fixes' error is the receiver's own.
  bool gps_datum_at_first_fix = true;
  MultipathStepOptions jumps;
};

// The bias state's Gauss-Markov process (std m, time constant s) for a receiver error of sigma and tau
// (see gps_datum_at_first_fix).
struct GpsBiasProcess
{
  double std_m, time_constant_s;
};
GpsBiasProcess gpsBiasProcess(const GpsFixOptions& options, double receiver_std_m);

class GpsFixModel
{
public:
  explicit GpsFixModel(const GpsFixOptions& options);

  // The wheels' forward speed (m/s) at time_s with the filter's heading then: the dead reckoning the
  // fixes are compared with.
  void addOdometry(double time_s, double forward_speed_mps, double yaw_rad);
  // A fix (x, y rows) as it is to be fused: white variance, the gate. Returns false when it has no rows.
  bool adjust(filter::Measurement& measurement);
  // The filter's outcome of the fix adjust prepared.
  void afterUpdate(const filter::UpdateResult& result);
  // The learnt Gauss-Markov sigma at the configured time constant into the filter's GPS-bias processes;
  // true when it changed them.
  bool learnedProcess(filter::BiasStateOptions& process) const;
  // A fix `lag_s` late, moved along by the filter's velocity.
  void bringForward(const filter::Ekf& filter, filter::Measurement& measurement, double lag_s);

  double processStd() const { return process_std_m_; }
  std::uint64_t gated() const { return gated_; }
  std::uint64_t heldAsJumps() const { return jumps_.held(); }
  std::uint64_t restated() const { return restated_; }
  // After a jump of the clock: the dead reckoning restarts, what was learnt stays.
  void restartClock();
  void reset() { *this = GpsFixModel(options_); }
  const GpsFixOptions& options() const { return options_; }

private:
  GpsFixOptions options_;
  GpsErrorProcessEstimator error_process_;
  MultipathStepDetector jumps_;
  double process_std_m_;  // the bias state's Gauss-Markov sigma (gpsBiasProcess), as of the last fix
  bool pending_ = false;  // a fix prepared by adjust awaits its outcome
  std::uint64_t gated_ = 0;
  std::uint64_t restated_ = 0;
};

}  // namespace chair
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_CHAIR_GPS_FIX_MODEL_H
