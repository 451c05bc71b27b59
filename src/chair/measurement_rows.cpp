#include "wheelchair_localization/chair/measurement_rows.h"

namespace wheelchair_localization
{
namespace chair
{

using filter::Measurement;

int findRow(const Measurement& measurement, int state_index)
{
  for (int row = 0; row < measurement.size(); ++row)
  {
    if (measurement.state_indices[row] == state_index)
    {
      return row;
    }
  }
  return -1;
}

namespace
{
void writeRow(Measurement& measurement, int row, double value, double variance)
{
  measurement.values(row) = value;
  measurement.covariance.row(row).setZero();
  measurement.covariance.col(row).setZero();
  measurement.covariance(row, row) = variance;
}

int addRow(Measurement& measurement, int state_index)
{
  const int row = measurement.size();
  measurement.values.conservativeResize(row + 1);
  measurement.covariance.conservativeResize(row + 1, row + 1);
  measurement.state_indices[row] = state_index;
  return row;
}
}  // namespace

void setRow(Measurement& measurement, int state_index, double value, double variance)
{
  int row = findRow(measurement, state_index);
  writeRow(measurement, row >= 0 ? row : addRow(measurement, state_index), value, variance);
}

int appendRow(Measurement& measurement, int state_index, double value, double variance)
{
  const int row = addRow(measurement, state_index);
  writeRow(measurement, row, value, variance);
  return row;
}

void removeRow(Measurement& measurement, int row)
{
  const int m = measurement.size();
  for (int r = row; r + 1 < m; ++r)
  {
    measurement.state_indices[r] = measurement.state_indices[r + 1];
    measurement.values(r) = measurement.values(r + 1);
  }
  filter::MeasurementMatrix kept(m - 1, m - 1);
  for (int r = 0, rr = 0; r < m; ++r)
  {
    if (r == row)
    {
      continue;
    }
    for (int c = 0, cc = 0; c < m; ++c)
    {
      if (c != row)
      {
        kept(rr, cc++) = measurement.covariance(r, c);
      }
    }
    ++rr;
  }
  measurement.values.conservativeResize(m - 1);
  measurement.covariance = kept;
}

}  // namespace chair
}  // namespace wheelchair_localization
