// What the wheelchair-model gtests share: sensor ids, a two-row measurement, a planar filter (with
// the model's bias states), and the model with its main options on.
#ifndef WHEELCHAIR_LOCALIZATION_TEST_CHAIR_TEST_SUPPORT_H
#define WHEELCHAIR_LOCALIZATION_TEST_CHAIR_TEST_SUPPORT_H

#include "scalar_measurement.h"
#include "wheelchair_localization/chair/chair_model.h"
#include "wheelchair_localization/filter/ekf.h"
#include "wheelchair_localization/filter/fusion_scheduler.h"

namespace wheelchair_localization
{
namespace chair_test
{
constexpr int kOdometry = 0;
constexpr int kImu = 1;
constexpr int kGps = 2;
constexpr int kGpsVelocity = 3;

inline filter::Measurement twoRows(int index_a, double a, int index_b, double b, double variance, double time_s,
                                   int sensor)
{
  filter::Measurement m = scalarMeasurement(index_a, a, variance, time_s, sensor);
  chair::setRow(m, index_b, b, variance);
  return m;
}

inline filter::EkfOptions planarOptions()
{
  filter::EkfOptions options;
  options.process_noise.covariance_per_s = filter::StateMatrix::Identity() * 0.01;
  options.initial_covariance = filter::StateMatrix::Identity() * 1e-6;
  options.two_d_mode = true;
  return options;
}

inline chair::ChairModelOptions allOn()
{
  chair::ChairModelOptions options;
  options.odometry_sensor_id = kOdometry;
  options.imu_sensor_id = kImu;
  options.gps_sensor_id = kGps;
  options.wheels.diff_drive_constraint = options.wheels.zero_velocity_updates = true;
  options.gyro_bias.gyro_bias_estimation = true;
  options.compass.magnetic_disturbance_rejection = options.gps.gps_bias_estimation = true;
  return options;
}

// The planar filter with the bias states the model's options ask for (a filter the model adjusts needs them).
inline filter::EkfOptions filterFor(const chair::ChairModelOptions& chair_options)
{
  filter::EkfOptions options = planarOptions();
  options.bias_states = chair::biasStateOptions(chair_options);
  return options;
}

// A parked chair for `seconds`: its heading once at t = 0, then its gyro reading `gyro_yaw_rate` (a bias;
// 0.0035 rad/s noise) at 100 Hz and the wheels standing still at 50 Hz.
inline void parkWithBiasedGyro(filter::FusionScheduler& scheduler, double gyro_yaw_rate, double seconds)
{
  scheduler.enqueue(scalarMeasurement(filter::kYaw, 0.0, 1e-6, 0.0, kImu));
  for (int i = 1; i <= static_cast<int>(seconds * 100.0); ++i)
  {
    const double t = i * 0.01;
    scheduler.enqueue(scalarMeasurement(filter::kVyaw, gyro_yaw_rate, 0.0035 * 0.0035, t, kImu));
    if (i % 2 == 0)
    {
      scheduler.enqueue(twoRows(filter::kVx, 0.0, filter::kVyaw, 0.0, 1e-2, t, kOdometry));
    }
    scheduler.integrateUpTo(t);
  }
}

}  // namespace chair_test
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_TEST_CHAIR_TEST_SUPPORT_H
