#include "wheelchair_localization/chair/gps_bias_model.h"

#include <algorithm>
#include <cmath>

namespace wheelchair_localization
{
namespace chair
{

namespace
{
// However small a fix claims its noise, the white part is at least this share of it.
constexpr double kMinWhiteFraction = 0.1;
}  // namespace

GpsBiasModel::GpsBiasModel(double time_constant_s, double std_m, double gate_sigma)
  : time_constant_s_(time_constant_s), std_m_(std_m), gate_sigma_(gate_sigma)
{
  variance_.fill(std_m * std_m);
}

void GpsBiasModel::predict(double time_s)
{
  if (time_s_ >= 0.0 && time_s > time_s_)
  {
    const double phi = std::exp(-(time_s - time_s_) / time_constant_s_);
    for (int axis = 0; axis < 2; ++axis)
    {
      bias_[axis] *= phi;
      variance_[axis] = phi * phi * variance_[axis] + std_m_ * std_m_ * (1.0 - phi * phi);
    }
  }
  time_s_ = std::max(time_s_, time_s);
}

bool GpsBiasModel::prepare(int axis, double fix_m, double reported_variance, double predicted_m,
                           double predicted_variance, double& fused_value, double& fused_variance)
{
  const double white = whiteVariance(reported_variance);
  const double innovation = fix_m - bias_[axis] - predicted_m;
  const double total = white + variance_[axis] + predicted_variance;
  if (innovation * innovation > gate_sigma_ * gate_sigma_ * total)
  {
    ++rejected_;
    pending_total_variance_[axis] = 0.0;
    return false;
  }
  fused_value = fix_m - bias_[axis];
  fused_variance = white + variance_[axis];
  pending_innovation_[axis] = innovation;
  pending_total_variance_[axis] = total;
  return true;
}

double GpsBiasModel::whiteVariance(double reported_variance) const
{
  return std::max(reported_variance - std_m_ * std_m_, kMinWhiteFraction * reported_variance);
}

void GpsBiasModel::learn(int axis)
{
  if (pending_total_variance_[axis] <= 0.0)
  {
    return;
  }
  const double gain = variance_[axis] / pending_total_variance_[axis];
  bias_[axis] += gain * pending_innovation_[axis];
  variance_[axis] *= 1.0 - gain;
  pending_total_variance_[axis] = 0.0;
}

}  // namespace chair
}  // namespace wheelchair_localization
