// One predict + correct of the ROS-free filter core for the measurements the
// chair produces: wheel odometry twist (vx, vy, vyaw: 3 values), IMU (roll,
// pitch, yaw, three rates, three accelerations: 9 values) and a GPS position
// (x, y: 2 values), in full 3D and in two_d_mode; and the same with the seven bias states
// (bias_states.h) on, the IMU's rates then seeing the gyro bias. Google Benchmark flags
// (--benchmark_format=json, --benchmark_filter=...) work as usual.
#include <benchmark/benchmark.h>

#include "wheelchair_localization/filter/ekf.h"

using namespace wheelchair_localization::filter;

namespace
{

Measurement makeMeasurement(std::initializer_list<int> indices)
{
  Measurement m;
  int row = 0;
  m.values.resize(static_cast<int>(indices.size()));
  m.covariance = MeasurementMatrix::Identity(m.values.size(), m.values.size()) * 0.01;
  for (int index : indices)
  {
    m.state_indices[row] = index;
    m.values(row) = 0.01 * (row + 1);
    ++row;
  }
  return m;
}

void runPredictCorrect(benchmark::State& state, const Measurement& measurement, bool two_d_mode,
                       bool bias_states = false)
{
  EkfOptions options;
  options.two_d_mode = two_d_mode;
  for (int i = 0; bias_states && i < kBiasStateSize; ++i)
  {
    options.bias_states.models[i].enabled = true;
    options.bias_states.models[i].initial_std = 0.01;
    options.bias_states.models[i].random_walk = 1e-5;
  }
  options.process_noise.covariance_per_s = StateMatrix::Identity() * 0.01;
  Ekf ekf(options);
  StateVector x = StateVector::Zero();
  x(kVx) = 1.0;
  x(kVyaw) = 0.1;
  ekf.setState(x, StateMatrix::Identity() * 0.1);
  for (auto _ : state)
  {
    ekf.predict(0.01);
    if (bias_states)
    {
      // As the wheelchair model's gyro model builds it: the selection, plus the bias on each rate row.
      MeasurementJacobian jacobian = MeasurementJacobian::selection(ekf.state(), measurement);
      for (int r = 0; r < measurement.size(); ++r)
      {
        const int axis = measurement.state_indices[r] - kVroll;
        if (axis >= 0 && axis < 3)
        {
          jacobian.predicted(r) += ekf.biasState()(kGyroBiasRoll + axis);
          jacobian.bias_jacobian(r, kGyroBiasRoll + axis) = 1.0;
          jacobian.freezeBias(kGyroBiasRoll + axis);
        }
      }
      benchmark::DoNotOptimize(ekf.correct(measurement, &jacobian));
    }
    else
    {
      benchmark::DoNotOptimize(ekf.correct(measurement));
    }
    benchmark::ClobberMemory();
  }
  state.counters["size"] = measurement.size();
}

void BM_OdometryTwist(benchmark::State& state, bool two_d)
{
  runPredictCorrect(state, makeMeasurement({ kVx, kVy, kVyaw }), two_d);
}
void BM_Imu(benchmark::State& state, bool two_d)
{
  runPredictCorrect(state, makeMeasurement({ kRoll, kPitch, kYaw, kVroll, kVpitch, kVyaw, kAx, kAy, kAz }), two_d);
}
void BM_GpsPosition(benchmark::State& state, bool two_d)
{
  runPredictCorrect(state, makeMeasurement({ kX, kY }), two_d);
}
void BM_BiasStatesOdometryTwist(benchmark::State& state)
{
  runPredictCorrect(state, makeMeasurement({ kVx, kVy, kVyaw }), false, true);
}
void BM_BiasStatesImu(benchmark::State& state)
{
  runPredictCorrect(state, makeMeasurement({ kRoll, kPitch, kYaw, kVroll, kVpitch, kVyaw, kAx, kAy, kAz }), false,
                    true);
}

}  // namespace

BENCHMARK_CAPTURE(BM_OdometryTwist, 3d, false);
BENCHMARK_CAPTURE(BM_OdometryTwist, two_d_mode, true);
BENCHMARK_CAPTURE(BM_Imu, 3d, false);
BENCHMARK_CAPTURE(BM_Imu, two_d_mode, true);
BENCHMARK_CAPTURE(BM_GpsPosition, 3d, false);
BENCHMARK_CAPTURE(BM_GpsPosition, two_d_mode, true);
BENCHMARK(BM_BiasStatesOdometryTwist);
BENCHMARK(BM_BiasStatesImu);

BENCHMARK_MAIN();
