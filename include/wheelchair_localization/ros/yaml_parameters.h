// A YAML parameter file read as rosparam would load it (YAML 1.1 scalars:
// true/yes/on are booleans, "1e-9" without a dot stays a string, quoted values
// are strings), without a master: for the offline runner and tests.
#ifndef WHEELCHAIR_LOCALIZATION_ROS_YAML_PARAMETERS_H
#define WHEELCHAIR_LOCALIZATION_ROS_YAML_PARAMETERS_H

#include <stdexcept>
#include <string>

#include <XmlRpcValue.h>

namespace wheelchair_localization
{
namespace ros_interface
{

class YamlParameterError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

// The document's top-level mapping as a struct (an empty struct for an empty document).
XmlRpc::XmlRpcValue parseYamlParameters(const std::string& text);
XmlRpc::XmlRpcValue loadYamlParameterFile(const std::string& path);
// One scalar as rosparam types it ("3" -> int, "0.5" -> double, "true" -> bool, else string).
XmlRpc::XmlRpcValue yamlScalar(const std::string& text, bool quoted);

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_YAML_PARAMETERS_H
