// ekf_node's wheelchair options (our additions to robot_localization's
// parameters, all off by default), read and validated for loadEkfNodeParameters.
#ifndef WHEELCHAIR_LOCALIZATION_ROS_CHAIR_MODEL_PARAMETERS_H
#define WHEELCHAIR_LOCALIZATION_ROS_CHAIR_MODEL_PARAMETERS_H

#include <string>
#include <vector>

#include "wheelchair_localization/ros/parameter_source.h"

#include "wheelchair_localization/chair/chair_model.h"

namespace wheelchair_localization
{
namespace ros_interface
{

struct SensorParameters;

// Each option's default is its options struct's; a name read here is known to the unused-parameter
// report (RecordingParameterSource) without being listed again.
chair::ChairModelOptions loadChairModelOptions(const ParameterSource& source,
                                               const std::vector<SensorParameters>& sensors, bool smooth_lagged_data);

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_CHAIR_MODEL_PARAMETERS_H
