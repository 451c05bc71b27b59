// filter_host's own parameter: which ekf_node and navsat_transform_node
// instances it runs in its one process, by name, with their remappings, as a
// launch file would start them as separate nodes. Each hosted node reads its
// parameters from its own name's namespace (/ekf_odom/frequency...), so a YAML
// loaded for a separate node works unchanged.
#ifndef WHEELCHAIR_LOCALIZATION_ROS_FILTER_HOST_PARAMETERS_H
#define WHEELCHAIR_LOCALIZATION_ROS_FILTER_HOST_PARAMETERS_H

#include <map>
#include <string>
#include <vector>

#include "wheelchair_localization/ros/parameter_source.h"

namespace wheelchair_localization
{
namespace ros_interface
{

struct HostedNodeParameters
{
  enum class Type
  {
    kEkfNode,
    kNavSatTransformNode,
  };
  Type type = Type::kEkfNode;
  std::string name;                               // relative: resolved in the host's namespace
  std::map<std::string, std::string> remappings;  // from -> to, as <remap> or from:=to would give them
};

// ~nodes: a list of {type: ekf_node | navsat_transform_node, name: NAME, remap: ["from:=to", ...]}
// (remap optional), run in that order in each wake-up. Throws ParameterError("nodes", ...) for a
// missing or malformed list, an unknown type or key, a bad or repeated name, or a bad remapping.
std::vector<HostedNodeParameters> loadFilterHostParameters(const ParameterSource& source);

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_FILTER_HOST_PARAMETERS_H
