#include "wheelchair_localization/ros/parameter_reading.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include <XmlRpcValue.h>

namespace wheelchair_localization
{
namespace ros_interface
{
namespace
{

std::string rangeText(double min_value, double max_value)
{
  std::ostringstream text;
  text << "[" << min_value << ", " << max_value << "]";
  return text.str();
}

bool fetch(const ParameterSource& source, const std::string& name, XmlRpc::XmlRpcValue& value)
{
  return source.fetch(name, value);
}

double toDouble(const std::string& name, XmlRpc::XmlRpcValue& value)
{
  switch (value.getType())
  {
    case XmlRpc::XmlRpcValue::TypeDouble:
      return static_cast<double>(value);
    case XmlRpc::XmlRpcValue::TypeInt:
      return static_cast<int>(value);
    case XmlRpc::XmlRpcValue::TypeString:
    {
      // YAML 1.1 reads "1e-9" (no dot) as a string; robot_localization accepts
      // such numbers, so existing configurations must keep working.
      const std::string text = static_cast<std::string>(value);
      char* end = nullptr;
      const double parsed = std::strtod(text.c_str(), &end);
      if (!text.empty() && end != nullptr && *end == '\0')
      {
        return parsed;
      }
      throw ParameterError(name, "is the string '" + text + "', must be a number");
    }
    default:
      throw ParameterError(name, "must be a number");
  }
}

}  // namespace

bool readBool(const ParameterSource& source, const std::string& name, bool default_value)
{
  XmlRpc::XmlRpcValue value;
  if (!fetch(source, name, value))
  {
    return default_value;
  }
  if (value.getType() != XmlRpc::XmlRpcValue::TypeBoolean)
  {
    throw ParameterError(name, "must be true or false");
  }
  return static_cast<bool>(value);
}

int readInt(const ParameterSource& source, const std::string& name, int default_value, int min_value, int max_value)
{
  XmlRpc::XmlRpcValue value;
  if (!fetch(source, name, value))
  {
    return default_value;
  }
  if (value.getType() != XmlRpc::XmlRpcValue::TypeInt)
  {
    throw ParameterError(name, "must be an integer in " + rangeText(min_value, max_value));
  }
  const int result = static_cast<int>(value);
  if (result < min_value || result > max_value)
  {
    throw ParameterError(name, "is " + std::to_string(result) + ", must be in " + rangeText(min_value, max_value));
  }
  return result;
}

double readDouble(const ParameterSource& source, const std::string& name, double default_value, double min_value,
                  double max_value)
{
  XmlRpc::XmlRpcValue value;
  if (!fetch(source, name, value))
  {
    return default_value;
  }
  const double result = toDouble(name, value);
  if (!std::isfinite(result) || result < min_value || result > max_value)
  {
    std::ostringstream text;
    text << "is " << result << ", must be a finite number in " << rangeText(min_value, max_value);
    throw ParameterError(name, text.str());
  }
  return result;
}

std::string readString(const ParameterSource& source, const std::string& name, const std::string& default_value)
{
  XmlRpc::XmlRpcValue value;
  if (!fetch(source, name, value))
  {
    return default_value;
  }
  if (value.getType() != XmlRpc::XmlRpcValue::TypeString)
  {
    throw ParameterError(name, "must be a string");
  }
  return static_cast<std::string>(value);
}

std::vector<double> readDoubleList(const ParameterSource& source, const std::string& name)
{
  XmlRpc::XmlRpcValue value;
  std::vector<double> result;
  if (!fetch(source, name, value))
  {
    return result;
  }
  if (value.getType() != XmlRpc::XmlRpcValue::TypeArray)
  {
    throw ParameterError(name, "must be a list of numbers");
  }
  for (int i = 0; i < value.size(); ++i)
  {
    const double element = toDouble(name + "[" + std::to_string(i) + "]", value[i]);
    if (!std::isfinite(element))
    {
      throw ParameterError(name, "element " + std::to_string(i) + " is not finite");
    }
    result.push_back(element);
  }
  return result;
}

std::vector<bool> readBoolList(const ParameterSource& source, const std::string& name)
{
  XmlRpc::XmlRpcValue value;
  std::vector<bool> result;
  if (!fetch(source, name, value))
  {
    return result;
  }
  if (value.getType() != XmlRpc::XmlRpcValue::TypeArray)
  {
    throw ParameterError(name, "must be a list of true/false values");
  }
  for (int i = 0; i < value.size(); ++i)
  {
    if (value[i].getType() != XmlRpc::XmlRpcValue::TypeBoolean)
    {
      throw ParameterError(name, "element " + std::to_string(i) + " must be true or false");
    }
    result.push_back(static_cast<bool>(value[i]));
  }
  return result;
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
