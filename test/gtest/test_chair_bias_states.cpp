// The wheelchair model with its biases as filter states (biasStateOptions): the
// scheduler, the model and the augmented filter together, on synthetic sensor streams.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "chair_test_support.h"
#include "wheelchair_localization/filter/angles.h"
#include "wheelchair_localization/filter/fusion_scheduler.h"

using namespace wheelchair_localization;
using namespace wheelchair_localization::chair_test;
using chair::ChairModel;
using chair::ChairModelOptions;
using filter::Measurement;

namespace
{

ChairModelOptions biasStatesOn()
{
  ChairModelOptions options = allOn();
  options.compass.magnetic_disturbance_rejection = false;
  options.gps_velocity_sensor_id = kGpsVelocity;
  options.odometry_scale.odometry_scale_estimation = true;
  return options;
}

// The model and its scheduler, for a chair that may already be moving when the filter starts.
struct MovingChair
{
  MovingChair(const ChairModelOptions& options, double initial_speed_variance)
    : model(options)
    , scheduler(withSpeedVariance(filterFor(options), initial_speed_variance), filter::SchedulerOptions())
  {
    scheduler.setAdjuster(&model);
  }
  static filter::EkfOptions withSpeedVariance(filter::EkfOptions options, double variance)
  {
    options.initial_covariance(filter::kVx, filter::kVx) = variance;
    return options;
  }
  ChairModel model;
  filter::FusionScheduler scheduler;
};

}  // namespace

TEST(ChairBiasStates, TheOptionsChooseTheStatesAndTheirProcesses)
{
  ChairModelOptions options = biasStatesOn();
  options.gyro_bias.gyro_bias_initial_std_radps = 0.004;
  options.gps.gps_bias_std_m = 1.5;
  options.gps.gps_bias_time_constant_s = 120.0;
  const filter::BiasStateOptions states = chair::biasStateOptions(options);
  EXPECT_TRUE(states.models[filter::kGyroBiasYaw].enabled);
  EXPECT_DOUBLE_EQ(states.models[filter::kGyroBiasYaw].initial_std, 0.004);
  EXPECT_EQ(states.models[filter::kGyroBiasYaw].time_constant_s, 0.0);  // a random walk
  EXPECT_TRUE(states.models[filter::kOdometryScale].enabled);
  EXPECT_TRUE(states.models[filter::kOdometryYawRateScale].enabled);
  // The map's origin is the first fix (the default): the error relative to it, sqrt(2) sigma over 2 tau.
  EXPECT_DOUBLE_EQ(states.models[filter::kGpsBiasY].initial_std, 1.5 * std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(states.models[filter::kGpsBiasY].time_constant_s, 240.0);
  options.gps.gps_datum_at_first_fix = false;  // a surveyed datum: the receiver's own error
  const filter::BiasStateOptions surveyed = chair::biasStateOptions(options);
  EXPECT_DOUBLE_EQ(surveyed.models[filter::kGpsBiasY].initial_std, 1.5);
  EXPECT_DOUBLE_EQ(surveyed.models[filter::kGpsBiasY].time_constant_s, 120.0);
  options.odometry_scale.odometry_scale_estimation = options.gps.gps_bias_estimation = false;
  const filter::BiasStateOptions gyro_only = chair::biasStateOptions(options);
  EXPECT_FALSE(gyro_only.models[filter::kOdometryScale].enabled);
  EXPECT_FALSE(gyro_only.models[filter::kGpsBiasX].enabled);
  options.gyro_bias.gyro_bias_estimation = false;
  EXPECT_FALSE(chair::biasStateOptions(options).any());
}

TEST(ChairBiasStates, AFilterWithoutTheModelsBiasStatesIsRefused)
{
  // The model's gyro, wheel and GPS models are measurements of the bias states: a filter built without
  // them would fuse the gyro's rates uncorrected, silently. It is a programming error, said at once.
  const ChairModelOptions options = biasStatesOn();
  filter::FusionScheduler scheduler(planarOptions(), filter::SchedulerOptions());
  ChairModel model(options);
  scheduler.setAdjuster(&model);
  scheduler.enqueue(scalarMeasurement(filter::kYaw, 0.0, 1e-6, 0.0, kImu));
  scheduler.integrateUpTo(0.0);
  scheduler.enqueue(scalarMeasurement(filter::kVyaw, 0.01, 1e-5, 0.01, kImu));
  EXPECT_THROW(scheduler.integrateUpTo(0.01), std::logic_error);
}

TEST(ChairBiasStates, AParkedChairTeachesTheFilterItsGyroBias)
{
  const ChairModelOptions options = biasStatesOn();
  filter::FusionScheduler scheduler(filterFor(options), filter::SchedulerOptions());
  ChairModel model(options);
  scheduler.setAdjuster(&model);
  parkWithBiasedGyro(scheduler, 0.01, 30.0);
  // Without the model the same gyro turns the parked chair by its bias times the time.
  filter::FusionScheduler baseline(planarOptions(), filter::SchedulerOptions());
  parkWithBiasedGyro(baseline, 0.01, 30.0);
  EXPECT_GT(std::abs(baseline.filter().state()(filter::kYaw)), 0.1);
  const filter::Ekf& ekf = scheduler.filter();
  EXPECT_NEAR(ekf.biasState()(filter::kGyroBiasYaw), 0.01, 5e-4);
  EXPECT_LT(std::abs(ekf.state()(filter::kYaw)), 0.01);
  const chair::ChairModelStatus status = model.status(scheduler.stateTime());
  EXPECT_NEAR(status.gyro_bias_radps[2], 0.01, 5e-4);
  EXPECT_GT(status.gyro_bias_std_radps[2], 0.0);
  EXPECT_LT(status.gyro_bias_std_radps[2], 5e-4);
  EXPECT_GT(status.zero_velocity_updates, 0u);
}

namespace
{

struct DopplerDrive
{
  double yaw_rad, wheel_speed_mps, noise_std_mps;
  int seconds;
  unsigned seed;
  int zeroed_every;  // every n-th epoch's velocity zeroed, as static navigation does (0: none)
};

// Straight at 1 m/s along the drive's heading: the wheels at 50 Hz, the heading and the receiver's ENU
// velocity (reported as the datasheet's 0.1 m/s per axis) once a second.
chair::ChairModelStatus driveWithDoppler(MovingChair& chair, const DopplerDrive& drive)
{
  std::mt19937 random(drive.seed);
  std::normal_distribution<double> doppler_noise(0.0, drive.noise_std_mps);
  chair.scheduler.enqueue(scalarMeasurement(filter::kYaw, drive.yaw_rad, 1e-6, 0.0, kImu));
  for (int i = 1; i <= 50 * drive.seconds; ++i)
  {
    const double t = i * 0.02;
    chair.scheduler.enqueue(twoRows(filter::kVx, drive.wheel_speed_mps, filter::kVyaw, 0.0, 1e-4, t, kOdometry));
    if (i % 50 == 0)
    {
      const bool zeroed = drive.zeroed_every > 0 && (i / 50) % drive.zeroed_every == 0;
      const double east = std::cos(drive.yaw_rad) + doppler_noise(random);
      const double north = std::sin(drive.yaw_rad) + doppler_noise(random);
      chair.scheduler.enqueue(scalarMeasurement(filter::kYaw, drive.yaw_rad, 1e-4, t, kImu));
      chair.scheduler.enqueue(
          twoRows(filter::kVx, zeroed ? 0.0 : east, filter::kVy, zeroed ? 0.0 : north, 0.01, t, kGpsVelocity));
    }
    chair.scheduler.integrateUpTo(t);
  }
  return chair.model.status(chair.scheduler.stateTime());
}

}  // namespace

TEST(ChairBiasStates, DopplerSpeedTeachesTheOdometryScale)
{
  // Straight ahead at 1 m/s; the wheels read 2% fast; the receiver's velocity with 0.1 m/s noise per axis,
  // and every tenth epoch's speed zeroed by static navigation.
  MovingChair chair(biasStatesOn(), 1.0);
  const chair::ChairModelStatus status = driveWithDoppler(chair, DopplerDrive{ 0.0, 1.02, 0.1, 240, 3, 10 });
  // 204 speeds of 0.1 m/s noise tell the scale to about 0.1 / sqrt(204) = 0.007.
  EXPECT_GT(status.odometry_scale_std, 0.004);
  EXPECT_LT(status.odometry_scale_std, 0.01);
  EXPECT_NEAR(status.odometry_scale, 1.02, 3.0 * status.odometry_scale_std);
  EXPECT_NEAR(chair.scheduler.filter().state()(filter::kVx) * status.odometry_scale, 1.02, 0.01);
  // The zeroed speeds are not the chair's, the first second's is not yet after 2 s of steady driving,
  // and the next eleven only teach the receiver's noise (ten samples' worth, faded over 30).
  EXPECT_EQ(status.ground_speeds_fused, 240u - 24u - 1u - 11u);
}

TEST(ChairBiasStates, GpsFixesAloneTeachTheOdometryScaleOverDistance)
{
  // East at 1 m/s for 400 s; the wheels read 2% fast; an error-free receiver once a second, no Doppler.
  // The fixes drift from the dead reckoning by 0.02 m per metre: far more than the GPS bias' 2 m over
  // 300 s can explain, so the filter takes it for the scale.
  ChairModelOptions options = biasStatesOn();
  options.gps_velocity_sensor_id = -1;
  MovingChair chair(options, 1.0);
  chair.scheduler.enqueue(scalarMeasurement(filter::kYaw, 0.0, 1e-6, 0.0, kImu));
  for (int i = 1; i <= 50 * 400; ++i)
  {
    const double t = i * 0.02;
    chair.scheduler.enqueue(twoRows(filter::kVx, 1.02, filter::kVyaw, 0.0, 1e-4, t, kOdometry));
    if (i % 50 == 0)
    {
      chair.scheduler.enqueue(scalarMeasurement(filter::kYaw, 0.0, 1e-4, t, kImu));
      chair.scheduler.enqueue(twoRows(filter::kX, t, filter::kY, 0.0, 4.0, t, kGps));
    }
    chair.scheduler.integrateUpTo(t);
  }
  const chair::ChairModelStatus status = chair.model.status(chair.scheduler.stateTime());
  EXPECT_LT(status.odometry_scale_std, 0.01);  // from the 2% prior
  EXPECT_GT(status.odometry_scale, 1.01);
  EXPECT_NEAR(status.odometry_scale, 1.02, 3.0 * status.odometry_scale_std);
  EXPECT_NEAR(chair.scheduler.filter().state()(filter::kVx), 1.0, 0.01);
}

TEST(ChairBiasStates, ANoisyReceiversVelocityDoesNotStretchTheScale)
{
  // Driving north-east at 1 m/s with true wheels, for an hour; the receiver's velocity has 0.3 m/s of
  // noise per axis but reports the datasheet's 0.1. Its magnitude would read 4.5% long (0.3^2 / 2), and
  // a filter that believed the 0.1 would hold that as the wheels' scale to within 0.3%: the speed along
  // the heading is unbiased, and its noise is learnt from the velocity across the heading.
  MovingChair chair(biasStatesOn(), 1.0);
  const chair::ChairModelStatus status = driveWithDoppler(chair, DopplerDrive{ 0.7, 1.0, 0.3, 3600, 5, 0 });
  EXPECT_NEAR(status.doppler_std_mps, 0.3, 0.06);
  const double fused = static_cast<double>(status.ground_speeds_fused);
  ASSERT_GT(fused, 3000.0);
  // Honest: about 0.3 / sqrt(fused), and the scale within three of it.
  EXPECT_GT(status.odometry_scale_std, 0.7 * 0.3 / std::sqrt(fused));
  EXPECT_NEAR(status.odometry_scale, 1.0, 3.0 * status.odometry_scale_std);
}

namespace
{

// Driving east at 1.5 m/s for ten minutes, the heading known; a fix each second whose error is a
// Gauss-Markov process (std_m over tau_s) plus 0.3 m of jitter. Returns the GPS-bias process the filter
// ends with (its stationary std).
double gpsBiasProcessStdAfterDriving(double std_m, double tau_s, chair::ChairModelStatus* status_out)
{
  ChairModelOptions options = biasStatesOn();
  options.gps.gps_bias_std_m = 2.0;
  options.gps.gps_bias_time_constant_s = 300.0;
  MovingChair chair(options, 4.0);
  filter::FusionScheduler& scheduler = chair.scheduler;
  const ChairModel& model = chair.model;
  std::mt19937 random(21);
  std::normal_distribution<double> unit(0.0, 1.0);
  double error_x = std_m * unit(random), error_y = std_m * unit(random);
  scheduler.enqueue(scalarMeasurement(filter::kYaw, 0.0, 1e-6, 0.0, kImu));
  for (int i = 1; i <= 50 * 600; ++i)
  {
    const double t = i * 0.02;
    scheduler.enqueue(twoRows(filter::kVx, 1.5, filter::kVyaw, 0.0, 1e-4, t, kOdometry));
    if (i % 50 == 0)
    {
      const double phi = std::exp(-1.0 / tau_s), drive = std_m * std::sqrt(1.0 - phi * phi);
      error_x = phi * error_x + drive * unit(random);
      error_y = phi * error_y + drive * unit(random);
      scheduler.enqueue(scalarMeasurement(filter::kYaw, 0.0, 1e-4, t, kImu));
      scheduler.enqueue(twoRows(filter::kX, 1.5 * t + error_x + 0.3 * unit(random), filter::kY,
                                error_y + 0.3 * unit(random), 9.0, t, kGps));
    }
    scheduler.integrateUpTo(t);
  }
  *status_out = model.status(scheduler.stateTime());
  return scheduler.filter().biasProcess().models[filter::kGpsBiasX].initial_std;
}

}  // namespace

TEST(ChairBiasStates, AReceiverThatWandersFasterThanConfiguredIsTrustedLess)
{
  // 4 m over 60 s wanders twenty times faster than the configured 2 m over 300 s: the filter's GPS-bias
  // states take a larger sigma (2 sigma^2 / tau learnt at the configured tau); a receiver steadier than
  // configured leaves the configured process as it is.
  chair::ChairModelStatus status;
  const double fast = gpsBiasProcessStdAfterDriving(4.0, 60.0, &status);
  EXPECT_GT(fast, 4.0);
  EXPECT_NEAR(status.gps_bias_process_std_m, fast, 0.01 * fast);  // applied when it moves by 0.1% or more
  const double steady = gpsBiasProcessStdAfterDriving(1.0, 900.0, &status);
  EXPECT_DOUBLE_EQ(steady, 2.0 * std::sqrt(2.0));  // the configured 2 m, relative to the first fix
}

TEST(ChairBiasStates, RelativeToTheFirstFixTheBiasStateHasTheErrorsVariance)
{
  // A receiver's error e(t), Gauss-Markov (sigma 2 m, tau 300 s), seen relative to the first fix:
  // e(t) - e(0). The bias state's process (sqrt(2) sigma, 2 tau) started at nil must have its variance,
  // 2 sigma^2 (1 - exp(-t / tau)), at every t: over minutes (the wander rate) and over hours (twice the
  // receiver's variance, which the receiver's own process would halve).
  chair::GpsFixOptions options;
  const chair::GpsBiasProcess process = chair::gpsBiasProcess(options, 2.0);
  const double sigma = 2.0, tau = 300.0, dt = 1.0;
  const int paths = 4000;
  std::mt19937 random(31);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double phi = std::exp(-dt / tau), drive = sigma * std::sqrt(1.0 - phi * phi);
  for (double t_s : { 30.0, 300.0, 1800.0 })
  {
    double sum_squares = 0.0;
    for (int p = 0; p < paths; ++p)
    {
      const double first = sigma * unit(random);
      double error = first;
      for (double t = dt; t <= t_s + 1e-9; t += dt)
      {
        error = phi * error + drive * unit(random);
      }
      sum_squares += (error - first) * (error - first);
    }
    const double seen = sum_squares / paths;
    const double decay = std::exp(-t_s / process.time_constant_s);
    const double state = process.std_m * process.std_m * (1.0 - decay * decay);
    EXPECT_NEAR(seen, state, 4.0 * std::sqrt(2.0 / paths) * state) << "after " << t_s << " s";
  }
}

TEST(ChairBiasStates, TheFirstCompassSampleStartsTheHeadingAsUncertainAsTheModelSays)
{
  // The filter initialises from its first measurement (robot_localization's way): a compass that the model
  // floors at 0.15 rad (a building's steel) must start the heading that uncertain, not at the 0.01 rad the
  // device claims; outdoors the place-to-place deviation is added to the first sample as to any other.
  for (const bool indoors : { true, false })
  {
    ChairModelOptions options = biasStatesOn();
    options.compass.compass_std_floor_rad = indoors ? 0.15 : 0.0;
    options.compass.compass_correlation_length_m = indoors ? 0.0 : 2.0;
    filter::FusionScheduler scheduler(filterFor(options), filter::SchedulerOptions());
    ChairModel model(options);
    scheduler.setAdjuster(&model);
    scheduler.enqueue(scalarMeasurement(filter::kYaw, 0.3, 1e-4, 0.01, kImu));
    scheduler.integrateUpTo(0.01);
    const double deviation_rad = options.compass.compass_local_deviation_std_rad;
    const double expected = indoors ? 0.15 * 0.15 : 1e-4 + deviation_rad * deviation_rad;
    EXPECT_NEAR(scheduler.filter().state()(filter::kYaw), 0.3, 1e-9) << indoors;
    EXPECT_NEAR(scheduler.filter().covariance()(filter::kYaw, filter::kYaw), expected, 1e-9) << indoors;
  }
}

TEST(ChairBiasStates, AGpsOffsetBecomesBiasAndAJumpIsNotFused)
{
  // A parked chair (wheels still), its GPS offset by 1.5 m east for ten minutes, then one fix 30 m off:
  // a step off the dead reckoning, held as a multipath jump; with that test off, the innovation gate
  // stops it.
  for (const double max_hold_s : { 30.0, 0.0 })
  {
    ChairModelOptions options = biasStatesOn();
    options.gps.gps_bias_time_constant_s = 300.0;
    options.gps.gps_bias_std_m = 2.0;
    options.gps.jumps.gps_jump_max_hold_s = max_hold_s;
    filter::EkfOptions filter_options = filterFor(options);
    // A parked chair's position does not wander: the offset can only be the GPS'.
    filter_options.process_noise.covariance_per_s(filter::kX, filter::kX) = 1e-8;
    filter_options.process_noise.covariance_per_s(filter::kY, filter::kY) = 1e-8;
    filter::FusionScheduler scheduler(filter_options, filter::SchedulerOptions());
    ChairModel model(options);
    scheduler.setAdjuster(&model);
    scheduler.enqueue(scalarMeasurement(filter::kYaw, 0.0, 1e-6, 0.0, kImu));
    for (int i = 1; i <= 600 * 50; ++i)
    {
      const double t = i * 0.02;
      scheduler.enqueue(twoRows(filter::kVx, 0.0, filter::kVyaw, 0.0, 1e-4, t, kOdometry));
      if (i % 50 == 0)
      {
        const double east = i == 600 * 50 ? 31.5 : 1.5;
        scheduler.enqueue(twoRows(filter::kX, east, filter::kY, 0.0, 9.0, t, kGps));
      }
      scheduler.integrateUpTo(t);
    }
    const chair::ChairModelStatus status = model.status(scheduler.stateTime());
    EXPECT_EQ(status.gps_fixes_held_as_jumps, max_hold_s > 0.0 ? 1u : 0u) << max_hold_s;
    EXPECT_EQ(status.gps_fixes_gated, max_hold_s > 0.0 ? 0u : 1u) << max_hold_s;
    EXPECT_NEAR(status.gps_bias_m[0], 1.5, 0.2) << max_hold_s;
    EXPECT_LT(std::abs(scheduler.filter().state()(filter::kX)), 0.2) << max_hold_s;
  }
}

TEST(ChairBiasStates, ATurnStartingBeforeTheWheelsSayItIsNotLearntAsBias)
{
  // Parked for 10 s with a gyro bias of 0.004 rad/s, then turning on the spot at 0.5 rad/s; the wheels'
  // messages show the turn 0.3 s late (a slow encoder board), so for 0.3 s the chair still looks parked.
  const ChairModelOptions options = biasStatesOn();
  filter::FusionScheduler scheduler(filterFor(options), filter::SchedulerOptions());
  ChairModel model(options);
  scheduler.setAdjuster(&model);
  const double bias = 0.004, turn_start_s = 10.0, wheel_lag_s = 0.3, rate = 0.5;
  scheduler.enqueue(scalarMeasurement(filter::kYaw, 0.0, 1e-6, 0.0, kImu));
  double true_yaw = 0.0;
  for (int i = 1; i <= 1200; ++i)  // 12 s at 100 Hz
  {
    const double t = i * 0.01;
    const double true_rate = t > turn_start_s ? rate : 0.0;
    true_yaw += true_rate * 0.01;
    scheduler.enqueue(scalarMeasurement(filter::kVyaw, true_rate + bias, 1e-6, t, kImu));
    if (i % 2 == 0)
    {
      const double wheel_rate = t > turn_start_s + wheel_lag_s ? rate : 0.0;
      scheduler.enqueue(twoRows(filter::kVx, 0.0, filter::kVyaw, wheel_rate, 1e-4, t, kOdometry));
    }
    scheduler.integrateUpTo(t);
  }
  const filter::Ekf& ekf = scheduler.filter();
  EXPECT_NEAR(ekf.biasState()(filter::kGyroBiasYaw), bias, 5e-4);
  EXPECT_NEAR(filter::wrapAngle(ekf.state()(filter::kYaw) - true_yaw), 0.0, 0.02);
}

TEST(ChairBiasStates, AStopDoesNotTeachTheOdometryScale)
{
  // 20 s straight at 1 m/s, the wheels right and their speeds reported to 0.1 m/s, then a stop: the filter's
  // speed still lags the wheels' zero when the still chair's zero velocity comes, which says nothing of the scale.
  MovingChair chair(biasStatesOn(), 1.0);
  chair.scheduler.enqueue(scalarMeasurement(filter::kYaw, 0.0, 1e-6, 0.0, kImu));
  double scale_before_stop = 0.0;
  for (int i = 1; i <= 50 * 23; ++i)
  {
    const double t = i * 0.02;
    const bool moving = t <= 20.0;
    chair.scheduler.enqueue(twoRows(filter::kVx, moving ? 1.0 : 0.0, filter::kVyaw, 0.0, 1e-2, t, kOdometry));
    chair.scheduler.integrateUpTo(t);
    if (moving)
    {
      scale_before_stop = chair.model.status(t).odometry_scale;
    }
  }
  const chair::ChairModelStatus status = chair.model.status(chair.scheduler.stateTime());
  EXPECT_GT(status.zero_velocity_updates, 50u);
  EXPECT_NEAR(status.odometry_scale, scale_before_stop, 1e-6);
}
