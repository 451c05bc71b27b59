#include "wheelchair_localization/ros/yaml_parameters.h"

#include <cmath>
#include <algorithm>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace wheelchair_localization
{
namespace ros_interface
{
namespace
{

// PyYAML's YAML 1.1 resolvers (what rosparam uses), decimal forms only.
const std::regex kBool("^(yes|Yes|YES|no|No|NO|true|True|TRUE|false|False|FALSE|on|On|ON|off|Off|OFF)$");
const std::regex kInt("^[-+]?(0|[1-9][0-9_]*)$");
const std::regex kFloat("^[-+]?([0-9][0-9_]*)?\\.[0-9_]*([eE][-+][0-9]+)?$");
const std::regex kInfinity("^[-+]?\\.(inf|Inf|INF)$");
const std::regex kNan("^\\.(nan|NaN|NAN)$");

std::string withoutUnderscores(std::string text)
{
  text.erase(std::remove(text.begin(), text.end(), '_'), text.end());
  return text;
}

XmlRpc::XmlRpcValue convert(const YAML::Node& node, const std::string& where)
{
  switch (node.Type())
  {
    case YAML::NodeType::Scalar:
      return yamlScalar(node.Scalar(), node.Tag() == "!");
    case YAML::NodeType::Sequence:
    {
      XmlRpc::XmlRpcValue array;
      array.setSize(static_cast<int>(node.size()));
      for (std::size_t i = 0; i < node.size(); ++i)
      {
        array[static_cast<int>(i)] = convert(node[i], where + "[" + std::to_string(i) + "]");
      }
      return array;
    }
    case YAML::NodeType::Map:
    {
      XmlRpc::XmlRpcValue members;
      members.begin();  // a struct even when empty
      for (const auto& member : node)
      {
        const std::string key = member.first.as<std::string>();
        members[key] = convert(member.second, where.empty() ? key : where + "/" + key);
      }
      return members;
    }
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      break;
  }
  throw YamlParameterError("parameter '" + where + "' has no value (rosparam cannot set a null)");
}

}  // namespace

XmlRpc::XmlRpcValue yamlScalar(const std::string& text, bool quoted)
{
  if (quoted)
  {
    return XmlRpc::XmlRpcValue(text);
  }
  if (std::regex_match(text, kBool))
  {
    const char first = text[0];
    const bool on =
        first == 'y' || first == 'Y' || first == 't' || first == 'T' || text == "on" || text == "On" || text == "ON";
    return XmlRpc::XmlRpcValue(on);
  }
  if (std::regex_match(text, kInt))
  {
    const long long value = std::stoll(withoutUnderscores(text));
    if (value >= std::numeric_limits<int>::min() && value <= std::numeric_limits<int>::max())
    {
      return XmlRpc::XmlRpcValue(static_cast<int>(value));
    }
    return XmlRpc::XmlRpcValue(static_cast<double>(value));  // as rosparam sends what XML-RPC cannot carry
  }
  if (std::regex_match(text, kFloat) && text != "." && text != "+." && text != "-.")
  {
    return XmlRpc::XmlRpcValue(std::stod(withoutUnderscores(text)));
  }
  if (std::regex_match(text, kInfinity))
  {
    return XmlRpc::XmlRpcValue(text[0] == '-' ? -std::numeric_limits<double>::infinity()
                                              : std::numeric_limits<double>::infinity());
  }
  if (std::regex_match(text, kNan))
  {
    return XmlRpc::XmlRpcValue(std::numeric_limits<double>::quiet_NaN());
  }
  return XmlRpc::XmlRpcValue(text);
}

XmlRpc::XmlRpcValue parseYamlParameters(const std::string& text)
{
  YAML::Node document;
  try
  {
    document = YAML::Load(text);
  }
  catch (const YAML::Exception& error)
  {
    throw YamlParameterError(std::string("not valid YAML: ") + error.what());
  }
  if (!document || document.IsNull())
  {
    XmlRpc::XmlRpcValue empty;
    empty.begin();
    return empty;
  }
  if (!document.IsMap())
  {
    throw YamlParameterError("a parameter file must be a mapping of names to values");
  }
  return convert(document, "");
}

XmlRpc::XmlRpcValue loadYamlParameterFile(const std::string& path)
{
  std::ifstream file(path);
  if (!file)
  {
    throw YamlParameterError("cannot read parameter file '" + path + "'");
  }
  std::ostringstream text;
  text << file.rdbuf();
  try
  {
    return parseYamlParameters(text.str());
  }
  catch (const YamlParameterError& error)
  {
    throw YamlParameterError(path + ": " + error.what());
  }
}

}  // namespace ros_interface
}  // namespace wheelchair_localization
