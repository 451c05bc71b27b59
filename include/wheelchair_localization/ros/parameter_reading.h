// Typed, validated reads of ROS parameters. Every failure names the parameter
// and the accepted range, so a bad YAML stops the node with a useful message.
#ifndef WHEELCHAIR_LOCALIZATION_ROS_PARAMETER_READING_H
#define WHEELCHAIR_LOCALIZATION_ROS_PARAMETER_READING_H

#include <stdexcept>
#include <string>
#include <vector>

#include "wheelchair_localization/ros/parameter_source.h"

namespace wheelchair_localization
{
namespace ros_interface
{

class ParameterError : public std::runtime_error
{
public:
  ParameterError(const std::string& name, const std::string& problem)
    : std::runtime_error("parameter '" + name + "' " + problem)
    , name_(name)
  {}
  const std::string& name() const { return name_; }

private:
  std::string name_;
};

// Reads a parameter the node is happy to default; a value of the wrong type is an error, not a default.
bool readBool(const ParameterSource& source, const std::string& name, bool default_value);
int readInt(const ParameterSource& source, const std::string& name, int default_value, int min_value, int max_value);
// Inclusive range; use +-infinity for an open end. Integers in YAML are accepted as doubles.
double readDouble(const ParameterSource& source, const std::string& name, double default_value, double min_value,
                  double max_value);
std::string readString(const ParameterSource& source, const std::string& name, const std::string& default_value);
// A list of numbers (ints or doubles); an empty result means the parameter is absent.
std::vector<double> readDoubleList(const ParameterSource& source, const std::string& name);
std::vector<bool> readBoolList(const ParameterSource& source, const std::string& name);

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_PARAMETER_READING_H
