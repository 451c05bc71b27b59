// What the parameter gtests share: the name a load refuses.
#ifndef WHEELCHAIR_LOCALIZATION_TEST_PARAMETER_TEST_SUPPORT_H
#define WHEELCHAIR_LOCALIZATION_TEST_PARAMETER_TEST_SUPPORT_H

#include <functional>
#include <string>

#include "wheelchair_localization/ros/parameter_reading.h"

namespace wheelchair_localization
{
namespace parameter_test
{

// The parameter a ParameterError from `load` names, or "" when `load` accepts what it reads.
inline std::string refusedParameter(const std::function<void()>& load)
{
  try
  {
    load();
  }
  catch (const ros_interface::ParameterError& error)
  {
    return error.name();
  }
  return "";
}

}  // namespace parameter_test
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_TEST_PARAMETER_TEST_SUPPORT_H
