// Where a node's parameters come from: the ROS parameter server (a live master),
// or a tree of values in memory (a YAML file read without a master: the offline
// runner, and tests). Names are relative to the node's private namespace, as in
// a YAML file loaded there ("odom0", "odom0_config", "wheel/base_m").
#ifndef WHEELCHAIR_LOCALIZATION_ROS_PARAMETER_SOURCE_H
#define WHEELCHAIR_LOCALIZATION_ROS_PARAMETER_SOURCE_H

#include <set>
#include <string>
#include <vector>

#include <XmlRpcValue.h>
#include <ros/node_handle.h>

namespace wheelchair_localization
{
namespace ros_interface
{

class ParameterSource
{
public:
  virtual ~ParameterSource() = default;
  // False when the parameter is absent.
  virtual bool fetch(const std::string& name, XmlRpc::XmlRpcValue& value) const = 0;
  virtual bool has(const std::string& name) const = 0;
  // Every leaf parameter under the namespace (nested ones as "a/b").
  virtual std::vector<std::string> names() const = 0;
};

class RosParameterSource : public ParameterSource
{
public:
  explicit RosParameterSource(const ros::NodeHandle& nh) : nh_(nh) {}
  bool fetch(const std::string& name, XmlRpc::XmlRpcValue& value) const override;
  bool has(const std::string& name) const override { return nh_.hasParam(name); }
  std::vector<std::string> names() const override;

private:
  ros::NodeHandle nh_;
};

// A struct of values (what rosparam would have set under the namespace).
class TreeParameterSource : public ParameterSource
{
public:
  TreeParameterSource();
  explicit TreeParameterSource(const XmlRpc::XmlRpcValue& root);
  // Sets (or replaces) one value; `name` may be nested ("a/b").
  void set(const std::string& name, const XmlRpc::XmlRpcValue& value);
  bool fetch(const std::string& name, XmlRpc::XmlRpcValue& value) const override;
  bool has(const std::string& name) const override;
  std::vector<std::string> names() const override;

private:
  const XmlRpc::XmlRpcValue* find(const std::string& name) const;
  XmlRpc::XmlRpcValue root_;
};

// Passes every question on to another source and remembers the names asked about: what a loader read,
// so that the parameters it did not read are reported without a second list of the names it knows.
class RecordingParameterSource : public ParameterSource
{
public:
  explicit RecordingParameterSource(const ParameterSource& inner) : inner_(inner) {}
  bool fetch(const std::string& name, XmlRpc::XmlRpcValue& value) const override
  {
    asked_.insert(name);
    return inner_.fetch(name, value);
  }
  bool has(const std::string& name) const override
  {
    asked_.insert(name);
    return inner_.has(name);
  }
  std::vector<std::string> names() const override { return inner_.names(); }
  bool asked(const std::string& name) const { return asked_.count(name) > 0; }

private:
  const ParameterSource& inner_;
  mutable std::set<std::string> asked_;
};

}  // namespace ros_interface
}  // namespace wheelchair_localization

#endif  // WHEELCHAIR_LOCALIZATION_ROS_PARAMETER_SOURCE_H
