// Editing a measurement's rows (the state elements it measures) in place: what the wheelchair model's
// pseudo-measurements and gates do to the sensors' measurements. ROS-free.
#ifndef WHEELCHAIR_LOCALIZATION_CHAIR_MEASUREMENT_ROWS_H
#define WHEELCHAIR_LOCALIZATION_CHAIR_MEASUREMENT_ROWS_H

#include "wheelchair_localization/filter/measurement.h"

namespace wheelchair_localization
{
namespace chair
{

// Measurement row helpers: the row measuring `state_index`, or -1.
int findRow(const filter::Measurement& measurement, int state_index);
// Sets (adding if absent) a row measuring state_index, uncorrelated with the others.
void setRow(filter::Measurement& measurement, int state_index, double value, double variance);
// Adds a row measuring state_index even where one already does (a second sensor's view of it); returns it.
int appendRow(filter::Measurement& measurement, int state_index, double value, double variance);
void removeRow(filter::Measurement& measurement, int row);

}  // namespace chair
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_CHAIR_MEASUREMENT_ROWS_H
