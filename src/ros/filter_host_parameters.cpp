#include "wheelchair_localization/ros/filter_host_parameters.h"

#include <set>

#include <ros/names.h>

#include "wheelchair_localization/ros/parameter_reading.h"

namespace wheelchair_localization
{
namespace ros_interface
{

namespace
{
const char* const kName = "nodes";

std::string stringMember(XmlRpc::XmlRpcValue& entry, const std::string& key, const std::string& where)
{
  if (!entry.hasMember(key) || entry[key].getType() != XmlRpc::XmlRpcValue::TypeString)
  {
    throw ParameterError(kName, where + " needs a string '" + key + "'");
  }
  return static_cast<std::string>(entry[key]);
}

bool validName(const std::string& name)
{
  std::string error;
  return !name.empty() && name[0] != '/' && name[0] != '~' && ros::names::validate(name, error);
}

std::map<std::string, std::string> remappings(XmlRpc::XmlRpcValue& entry, const std::string& where)
{
  std::map<std::string, std::string> result;
  if (!entry.hasMember("remap"))
  {
    return result;
  }
  XmlRpc::XmlRpcValue& list = entry["remap"];
  if (list.getType() != XmlRpc::XmlRpcValue::TypeArray)
  {
    throw ParameterError(kName, where + ": 'remap' must be a list of \"from:=to\" strings");
  }
  for (int i = 0; i < list.size(); ++i)
  {
    const std::string text =
        list[i].getType() == XmlRpc::XmlRpcValue::TypeString ? static_cast<std::string>(list[i]) : "";
    const std::size_t separator = text.find(":=");
    std::string error;
    if (separator == std::string::npos || separator == 0 || separator + 2 == text.size() ||
        !ros::names::validate(text.substr(0, separator), error) ||
        !ros::names::validate(text.substr(separator + 2), error))
    {
      throw ParameterError(
          kName, where + ": remap entry " + std::to_string(i) + " must be \"from:=to\" with two valid ROS names");
    }
    result[text.substr(0, separator)] = text.substr(separator + 2);
  }
  return result;
}
}  // namespace

std::vector<HostedNodeParameters> loadFilterHostParameters(const ParameterSource& source)
{
  XmlRpc::XmlRpcValue list;
  if (!source.fetch(kName, list) || list.getType() != XmlRpc::XmlRpcValue::TypeArray || list.size() == 0)
  {
    throw ParameterError(kName,
                         "must be a non-empty list of {type: ekf_node | navsat_transform_node, name: NAME, "
                         "remap: [\"from:=to\", ...]}");
  }
  std::vector<HostedNodeParameters> nodes;
  std::set<std::string> names;
  for (int i = 0; i < list.size(); ++i)
  {
    const std::string where = "entry " + std::to_string(i);
    XmlRpc::XmlRpcValue& entry = list[i];
    if (entry.getType() != XmlRpc::XmlRpcValue::TypeStruct)
    {
      throw ParameterError(kName, where + " must be a struct {type, name, remap}");
    }
    for (const auto& member : entry)
    {
      if (member.first != "type" && member.first != "name" && member.first != "remap")
      {
        throw ParameterError(kName, where + ": unknown key '" + member.first + "' (accepted: type, name, remap)");
      }
    }
    HostedNodeParameters node;
    const std::string type = stringMember(entry, "type", where);
    if (type == "ekf_node")
    {
      node.type = HostedNodeParameters::Type::kEkfNode;
    }
    else if (type == "navsat_transform_node")
    {
      node.type = HostedNodeParameters::Type::kNavSatTransformNode;
    }
    else
    {
      throw ParameterError(kName, where + ": type '" + type + "' is not ekf_node or navsat_transform_node");
    }
    node.name = stringMember(entry, "name", where);
    if (!validName(node.name))
    {
      throw ParameterError(kName, where + ": name '" + node.name + "' must be a valid relative ROS name");
    }
    if (!names.insert(node.name).second)
    {
      throw ParameterError(kName, where + ": name '" + node.name + "' is used twice");
    }
    node.remappings = remappings(entry, where);
    nodes.push_back(node);
  }
  return nodes;
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
