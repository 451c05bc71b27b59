#include "wheelchair_localization/ros/parameter_source.h"

#include <ros/param.h>

namespace wheelchair_localization
{
namespace ros_interface
{
namespace
{

std::vector<std::string> splitName(const std::string& name)
{
  std::vector<std::string> parts;
  std::string::size_type start = 0;
  while (start <= name.size())
  {
    const std::string::size_type slash = name.find('/', start);
    const std::string::size_type end = slash == std::string::npos ? name.size() : slash;
    if (end > start)
    {
      parts.push_back(name.substr(start, end - start));
    }
    start = end + 1;
  }
  return parts;
}

void collectLeaves(XmlRpc::XmlRpcValue& value, const std::string& prefix, std::vector<std::string>& names)
{
  if (value.getType() != XmlRpc::XmlRpcValue::TypeStruct)
  {
    names.push_back(prefix);
    return;
  }
  for (auto& member : value)
  {
    collectLeaves(member.second, prefix.empty() ? member.first : prefix + "/" + member.first, names);
  }
}

}  // namespace

bool RosParameterSource::fetch(const std::string& name, XmlRpc::XmlRpcValue& value) const
{
  return nh_.hasParam(name) && nh_.getParam(name, value);
}

std::vector<std::string> RosParameterSource::names() const
{
  std::vector<std::string> all_names;
  ros::param::getParamNames(all_names);
  const std::string prefix = nh_.getNamespace() == "/" ? "/" : nh_.getNamespace() + "/";
  std::vector<std::string> ours;
  for (const std::string& full : all_names)
  {
    if (full.compare(0, prefix.size(), prefix) == 0)
    {
      ours.push_back(full.substr(prefix.size()));
    }
  }
  return ours;
}

TreeParameterSource::TreeParameterSource()
{
  root_.begin();  // an empty struct, not an invalid value
}

TreeParameterSource::TreeParameterSource(const XmlRpc::XmlRpcValue& root) : root_(root)
{
  if (root_.getType() != XmlRpc::XmlRpcValue::TypeStruct)
  {
    root_ = XmlRpc::XmlRpcValue();
    root_.begin();
  }
}

void TreeParameterSource::set(const std::string& name, const XmlRpc::XmlRpcValue& value)
{
  const std::vector<std::string> parts = splitName(name);
  if (parts.empty())
  {
    return;
  }
  XmlRpc::XmlRpcValue* node = &root_;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i)
  {
    XmlRpc::XmlRpcValue& child = (*node)[parts[i]];
    if (child.getType() != XmlRpc::XmlRpcValue::TypeStruct)
    {
      child = XmlRpc::XmlRpcValue();
      child.begin();
    }
    node = &child;
  }
  (*node)[parts.back()] = value;
}

const XmlRpc::XmlRpcValue* TreeParameterSource::find(const std::string& name) const
{
  const XmlRpc::XmlRpcValue* node = &root_;
  for (const std::string& part : splitName(name))
  {
    if (node->getType() != XmlRpc::XmlRpcValue::TypeStruct || !node->hasMember(part))
    {
      return nullptr;
    }
    // XmlRpcValue has no const operator[] for members: the value is only read.
    node = &const_cast<XmlRpc::XmlRpcValue&>(*node)[part];
  }
  return node;
}

bool TreeParameterSource::fetch(const std::string& name, XmlRpc::XmlRpcValue& value) const
{
  const XmlRpc::XmlRpcValue* found = find(name);
  if (found == nullptr)
  {
    return false;
  }
  value = *found;
  return true;
}

bool TreeParameterSource::has(const std::string& name) const
{
  return find(name) != nullptr;
}

std::vector<std::string> TreeParameterSource::names() const
{
  std::vector<std::string> result;
  XmlRpc::XmlRpcValue copy = root_;
  for (auto& member : copy)
  {
    collectLeaves(member.second, member.first, result);
  }
  return result;
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
